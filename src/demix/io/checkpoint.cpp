#include "demix/io/checkpoint.hpp"

#include <hdf5.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>
#include <vector>

#include "demix/core/error.hpp"
#include "demix/core/file_write.hpp"

namespace fs = std::filesystem;

namespace demix {

namespace {

// HDF5 prints its own error stack by default; demix says what went wrong once.
void quietHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

hid_t memoryType(ScalarKind k) {
  switch (k) {
    case ScalarKind::Float64: return H5T_NATIVE_DOUBLE;
    case ScalarKind::Int32: return H5T_NATIVE_INT32;
    case ScalarKind::Int64: return H5T_NATIVE_INT64;
    case ScalarKind::UInt8: return H5T_NATIVE_UINT8;
  }
  return H5T_NATIVE_DOUBLE;
}
const char* kindName(ScalarKind k) {
  switch (k) {
    case ScalarKind::Float64: return "64-bit floats";
    case ScalarKind::Int32: return "32-bit integers";
    case ScalarKind::Int64: return "64-bit integers";
    case ScalarKind::UInt8: return "bytes";
  }
  return "?";
}

void setStringAttribute(hid_t obj, const char* name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, std::max<std::size_t>(1, value.size()));
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  std::string padded = value.empty() ? std::string(1, '\0') : value;
  H5Awrite(attr, type, padded.data());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

// false if the attribute is missing or not a string.
bool stringAttribute(hid_t obj, const char* name, std::string& value) {
  if (H5Aexists(obj, name) <= 0) return false;
  const hid_t attr = H5Aopen(obj, name, H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  bool ok = H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) == 0;
  if (ok) {
    std::vector<char> buf(H5Tget_size(type) + 1, '\0');
    const hid_t mem = H5Tcopy(type);
    ok = H5Aread(attr, mem, buf.data()) >= 0;
    H5Tclose(mem);
    value.assign(buf.data());
  }
  H5Tclose(type);
  H5Aclose(attr);
  return ok;
}

void setIntAttribute(hid_t obj, const char* name, long value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, H5T_NATIVE_INT64, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, H5T_NATIVE_INT64, &value);
  H5Aclose(attr);
  H5Sclose(space);
}

bool intAttribute(hid_t obj, const char* name, long& value) {
  if (H5Aexists(obj, name) <= 0) return false;
  const hid_t attr = H5Aopen(obj, name, H5P_DEFAULT);
  const bool ok = H5Aread(attr, H5T_NATIVE_INT64, &value) >= 0;
  H5Aclose(attr);
  return ok;
}

unsigned long crcOf(const void* data, std::size_t bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  const auto* p = static_cast<const Bytef*>(data);
  for (std::size_t done = 0; done < bytes;) {  // zlib takes at most 4 GiB a call
    const uInt n = uInt(std::min<std::size_t>(bytes - done, std::size_t(1) << 30));
    crc = crc32(crc, p + done, n);
    done += n;
  }
  return crc;
}

bool setCrcAttribute(hid_t set, unsigned long crc) {
  const std::uint32_t value = std::uint32_t(crc);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(set, "crc32", H5T_STD_U32LE, space, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = attr >= 0 && H5Awrite(attr, H5T_NATIVE_UINT32, &value) >= 0;
  if (attr >= 0) H5Aclose(attr);
  H5Sclose(space);
  return ok;
}

bool crcAttribute(hid_t set, unsigned long& crc) {
  if (H5Aexists(set, "crc32") <= 0) return false;
  std::uint32_t value = 0;
  const hid_t attr = H5Aopen(set, "crc32", H5P_DEFAULT);
  const bool ok = attr >= 0 && H5Aread(attr, H5T_NATIVE_UINT32, &value) >= 0;
  if (attr >= 0) H5Aclose(attr);
  crc = value;
  return ok;
}

// A StateArchive over an open HDF5 file: groups nest as the stores do.
class Hdf5Archive final : public StateArchive {
 public:
  Hdf5Archive(hid_t file, bool loading, std::string fileName)
      : loading_(loading), fileName_(std::move(fileName)) {
    groups_.push_back(file);
  }
  ~Hdf5Archive() override {
    for (std::size_t k = 1; k < groups_.size(); ++k) H5Gclose(groups_[k]);
    if (open_ >= 0) H5Dclose(open_);
  }
  bool loading() const override { return loading_; }

  void enter(const std::string& name) override {
    const hid_t g = loading_ ? H5Gopen2(groups_.back(), name.c_str(), H5P_DEFAULT)
                             : H5Gcreate2(groups_.back(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    path_.push_back(name);
    if (g < 0) fail("", loading_ ? "the group is missing" : "cannot create the group");
    groups_.push_back(g);
  }
  void leave() override {
    H5Gclose(groups_.back());
    groups_.pop_back();
    path_.pop_back();
  }

  [[noreturn]] void fail(const std::string& name, const std::string& what) override {
    const std::string msg = fileName_ + ": " + where(name) + ": " + what;
    if (loading_) throw InputError(msg + " (is it a checkpoint of this scenario?)");
    throw FileError(msg);
  }

 protected:
  // Each dataset carries the CRC-32 of its bytes (attribute `crc32`),
  // checked as it is read. (HDF5's Fletcher-32 filter was tried first: it
  // cannot tell a run of zero bytes from one of 0xff, as a flipped block of
  // zeros, an idle DE's rolling moments, turns them.)
  void write(const char* name, ScalarKind kind, std::size_t rows, std::size_t cols, const void* data) override {
    const hsize_t dims[2] = {rows, cols};
    const hid_t space = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
    const hid_t set = H5Dcreate2(groups_.back(), name, memoryType(kind), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bool ok = set >= 0 && (rows == 0 || H5Dwrite(set, memoryType(kind), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
    if (ok) ok = setCrcAttribute(set, crcOf(data, rows * cols * H5Tget_size(memoryType(kind))));
    if (set >= 0) H5Dclose(set);
    H5Sclose(space);
    if (!ok) fail(name, "cannot build the dataset in memory (out of memory?)");
  }

  std::size_t rows(const char* name, ScalarKind kind, std::size_t cols) override {
    if (open_ >= 0) H5Dclose(open_), open_ = -1;
    if (H5Lexists(groups_.back(), name, H5P_DEFAULT) <= 0) fail(name, "the dataset is missing");
    open_ = H5Dopen2(groups_.back(), name, H5P_DEFAULT);
    if (open_ < 0) fail(name, "cannot open the dataset");
    const hid_t type = H5Dget_type(open_);
    const H5T_class_t cls = H5Tget_class(type);
    const std::size_t size = H5Tget_size(type);
    H5Tclose(type);
    const bool floating = kind == ScalarKind::Float64;
    const std::size_t want = H5Tget_size(memoryType(kind));
    if ((floating ? cls != H5T_FLOAT : cls != H5T_INTEGER) || size != want)
      fail(name, std::string("expected ") + kindName(kind));
    const hid_t space = H5Dget_space(open_);
    const int rank = H5Sget_simple_extent_ndims(space);
    hsize_t dims[2] = {0, 1};
    if (rank == 1 || rank == 2) H5Sget_simple_extent_dims(space, dims, nullptr);
    H5Sclose(space);
    if (!(rank == 1 || rank == 2) || (rank == 1 ? 1 : dims[1]) != cols)
      fail(name, "expected rows of " + std::to_string(cols) + " values");
    return std::size_t(dims[0]);
  }

  void read(const char* name, void* data) override {
    const hid_t type = H5Dget_type(open_);
    // The memory type is the stored one's native form: checked in rows().
    const hid_t mem = H5Tget_native_type(type, H5T_DIR_ASCEND);
    const bool ok = H5Dread(open_, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
    const hid_t space = H5Dget_space(open_);
    const std::size_t bytes = std::size_t(H5Sget_simple_extent_npoints(space)) * H5Tget_size(mem);
    H5Sclose(space);
    unsigned long saved = 0;
    const bool hasCrc = crcAttribute(open_, saved);
    H5Tclose(mem);
    H5Tclose(type);
    H5Dclose(open_);
    open_ = -1;
    if (!ok) fail(name, "cannot read the dataset (the file is cut short?)");
    if (!hasCrc) fail(name, "the dataset has no checksum (crc32)");
    if (crcOf(data, bytes) != saved)
      throw InputError(fileName_ + ": " + where(name) + ": its checksum does not match: the file's bytes were changed "
                       "(by a disk, a copy or a transfer); restart from an earlier copy");
  }

 private:
  std::string where(const std::string& name) const {
    std::string w;
    for (const auto& p : path_) w += "/" + p;
    if (!name.empty()) w += "/" + name;
    return w.empty() ? "/" : w;
  }
  bool loading_;
  std::string fileName_;
  std::vector<hid_t> groups_;  // [0]: the file
  std::vector<std::string> path_;
  hid_t open_ = -1;            // the dataset rows() opened for read()
};

void header(StateArchive& a, CheckpointInfo& info) {
  a.text("scenario_text", info.scenarioText);
  a.text("overrides", info.overrides);
  a.value("step", info.step);
  a.value("time", info.time);
}

// Open `file` as a demix checkpoint of our version, or say why not.
hid_t openCheckpoint(const fs::path& file, CheckpointInfo& info) {
  quietHdf5();
  const std::string name = file.string();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(name + ": no such checkpoint file");
  if (H5Fis_hdf5(name.c_str()) <= 0)
    throw InputError(name + ": not a demix checkpoint (not an HDF5 file, or truncated)");
  const hid_t f = H5Fopen(name.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw InputError(name + ": not a demix checkpoint (HDF5 cannot open it: truncated?)");
  std::string format;
  long version = 0;
  if (!stringAttribute(f, "format", format) || format != kCheckpointFormat) {
    H5Fclose(f);
    throw InputError(name + ": an HDF5 file, but not a demix checkpoint (no format = \"" + kCheckpointFormat +
                     "\" attribute)");
  }
  if (!intAttribute(f, "version", version) || version != kCheckpointVersion) {
    H5Fclose(f);
    throw InputError(name + ": checkpoint format version " + std::to_string(version) + "; this demix reads version " +
                     std::to_string(kCheckpointVersion));
  }
  stringAttribute(f, "demix_version", info.demixVersion);
  stringAttribute(f, "run_id", info.runId);
  try {
    Hdf5Archive a(f, true, name);
    header(a, info);
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  return f;
}

}  // namespace

// The file is built in memory (HDF5's core driver, without a backing store)
// and written by demix in one piece: a disk that fills up fails a write of
// ours, whose cause is reported, never HDF5 half-way through its metadata
// (whose broken file then crashed the library at exit).
void writeCheckpoint(const fs::path& file, const CheckpointInfo& info, const std::function<void(StateArchive&)>& body) {
  quietHdf5();
  const std::string name = file.string();
  const hid_t access = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_fapl_core(access, std::size_t(64) << 20, false);
  const hid_t f = H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access);
  H5Pclose(access);
  if (f < 0) throw FileError(name + ": cannot build the checkpoint in memory");
  std::vector<char> image;
  try {
    setStringAttribute(f, "format", kCheckpointFormat);
    setIntAttribute(f, "version", kCheckpointVersion);
    setStringAttribute(f, "demix_version", info.demixVersion);
    setStringAttribute(f, "run_id", info.runId);
    {
      Hdf5Archive a(f, false, name);
      CheckpointInfo h = info;
      header(a, h);
      body(a);
    }
    if (H5Fflush(f, H5F_SCOPE_LOCAL) < 0) throw FileError(name + ": cannot complete the checkpoint in memory");
    const ssize_t size = H5Fget_file_image(f, nullptr, 0);
    if (size <= 0) throw FileError(name + ": cannot complete the checkpoint in memory");
    image.resize(std::size_t(size));
    if (H5Fget_file_image(f, image.data(), image.size()) != size)
      throw FileError(name + ": cannot complete the checkpoint in memory");
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  H5Fclose(f);
  writeFileAtomically(file, image);
}

CheckpointInfo readCheckpointInfo(const fs::path& file) {
  CheckpointInfo info;
  H5Fclose(openCheckpoint(file, info));
  return info;
}

void readCheckpoint(const fs::path& file, const std::function<void(StateArchive&)>& body) {
  CheckpointInfo info;
  const hid_t f = openCheckpoint(file, info);
  try {
    Hdf5Archive a(f, true, file.string());
    body(a);
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  H5Fclose(f);
}

namespace {
// Every dataset below an object, as raw bytes by path.
herr_t collectDataset(hid_t obj, const char* name, const H5O_info_t* info, void* out) {
  if (info->type != H5O_TYPE_DATASET) return 0;
  const hid_t set = H5Dopen2(obj, name, H5P_DEFAULT);
  const hid_t type = H5Dget_type(set);
  const hid_t space = H5Dget_space(set);
  const std::size_t n = std::size_t(H5Sget_simple_extent_npoints(space)) * H5Tget_size(type);
  std::vector<unsigned char> bytes(n);
  if (n) H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
  (*static_cast<std::map<std::string, std::pair<std::size_t, std::vector<unsigned char>>>*>(out))[name] = {
      H5Tget_size(type), std::move(bytes)};
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(set);
  return 0;
}

std::map<std::string, std::pair<std::size_t, std::vector<unsigned char>>> datasets(const fs::path& file,
                                                                                 const std::string& group) {
  CheckpointInfo info;
  const hid_t f = openCheckpoint(file, info);
  std::map<std::string, std::pair<std::size_t, std::vector<unsigned char>>> out;
  const hid_t g = H5Oopen(f, group.c_str(), H5P_DEFAULT);
  if (g >= 0) {
    H5Ovisit2(g, H5_INDEX_NAME, H5_ITER_INC, collectDataset, &out, H5O_INFO_BASIC);
    H5Oclose(g);
  }
  H5Fclose(f);
  return out;
}
}  // namespace

std::string checkpointDifference(const fs::path& a, const fs::path& b, const std::string& group, std::size_t maxLines) {
  const auto x = datasets(a, group), y = datasets(b, group);
  std::string out;
  std::size_t shown = 0;
  auto line = [&](const std::string& s) {
    if (shown++ < maxLines) out += s + "\n";
  };
  for (const auto& [name, dx] : x) {
    const auto it = y.find(name);
    if (it == y.end()) {
      line(group + "/" + name + ": only in " + a.string());
      continue;
    }
    const auto& dy = it->second;
    if (dx.second.size() != dy.second.size()) {
      line(group + "/" + name + ": " + std::to_string(dx.second.size()) + " against " +
           std::to_string(dy.second.size()) + " bytes");
      continue;
    }
    const std::size_t w = std::max<std::size_t>(1, dx.first);
    std::size_t differ = 0;
    for (std::size_t k = 0; k < dx.second.size(); k += w)
      if (std::memcmp(&dx.second[k], &dy.second[k], w) != 0) ++differ;
    if (differ)
      line(group + "/" + name + ": " + std::to_string(differ) + " of " + std::to_string(dx.second.size() / w) +
           " values differ");
  }
  for (const auto& [name, d] : y)
    if (!x.count(name)) line(group + "/" + name + ": only in " + b.string());
  if (!out.empty()) out.pop_back();
  return out;
}

std::string scenarioDifference(const std::string& saved, const std::string& now, std::size_t maxLines) {
  auto lines = [](const std::string& t) {
    std::vector<std::string> v;
    std::istringstream in(t);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  };
  const auto a = lines(saved), b = lines(now);
  std::string out;
  std::size_t shown = 0;
  for (std::size_t k = 0; k < std::max(a.size(), b.size()) && shown < maxLines; ++k) {
    const std::string x = k < a.size() ? a[k] : "(no line)", y = k < b.size() ? b[k] : "(no line)";
    if (x == y) continue;
    out += "line " + std::to_string(k + 1) + ": saved `" + x + "`, now `" + y + "`\n";
    ++shown;
  }
  if (!out.empty()) out.pop_back();
  return out;
}

}  // namespace demix
