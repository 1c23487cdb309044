#include "demix/io/output_dir.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "demix/core/error.hpp"
#include "demix/core/file_write.hpp"

namespace demix {

namespace fs = std::filesystem;

namespace {

constexpr int kMarkerVersion = 1;
constexpr const char* kStagingInfix = ".demix-staging-";
constexpr const char* kOldInfix = ".demix-old-";

std::string utcNow(const char* format) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char s[32];
  std::strftime(s, sizeof s, format, &utc);
  return s;
}

std::string newRunId() {
  std::random_device rd;
  return fmt::format("{}-{}-{:04x}", utcNow("%Y%m%dT%H%M%SZ"), getpid(), rd() & 0xffff);
}

// Whether `a` is `b` or a folder above it (both absolute and normal).
bool isSameOrAbove(const fs::path& a, const fs::path& b) {
  auto ai = a.begin(), bi = b.begin();
  for (; ai != a.end(); ++ai, ++bi)
    if (bi == b.end() || *ai != *bi) return false;
  return true;
}

void writeMarker(const fs::path& dir, const std::string& runId, const std::string& command, const std::string& state,
                 const std::vector<std::string>& files) {
  nlohmann::json j = {{"format", "demix-result"}, {"version", kMarkerVersion}, {"run_id", runId},
                      {"command", command},       {"state", state},          {"demix_version", DEMIX_VERSION},
                      {"written", utcNow("%Y-%m-%dT%H:%M:%SZ")},      {"files", files}};
  const fs::path tmp = dir / (std::string(kResultMarker) + ".tmp");
  {
    std::ofstream out(tmp);
    out << j.dump(1) << "\n";
    out.close();
    checkWritten(out, tmp);
  }
  std::error_code ec;
  fs::rename(tmp, dir / kResultMarker, ec);
  if (ec) throwWriteError(dir / kResultMarker, ec.value());
}

// The entries of `dir` that its marker does not list (the marker aside).
std::vector<std::string> foreignEntries(const fs::path& dir, const std::vector<std::string>& own) {
  const std::set<std::string> mine(own.begin(), own.end());
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name != kResultMarker && !mine.count(name)) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string listed(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < 3; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > 3) s += fmt::format(" and {} more", names.size() - 3);
  return s;
}

// An exclusive lock on a folder, or -1 if another process holds it.
int lockFolder(const fs::path& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return -1;
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Why `dir` may not be replaced, or "" if it may (absent, empty, or an
// earlier result holding only its own files).
std::string whyNotReplaceable(const fs::path& dir) {
  std::error_code ec;
  const auto st = fs::symlink_status(dir, ec);
  if (!fs::exists(st)) return "";
  if (fs::is_symlink(st)) return "is a symbolic link; give the folder it points to";
  if (!fs::is_directory(st)) return "exists and is not a folder";
  if (fs::is_empty(dir, ec)) return "";
  std::vector<std::string> own;
  if (!readResultMarker(dir, own))
    return "holds files that demix did not write (no " + std::string(kResultMarker) +
           " marker of an earlier result); choose another output directory";
  const auto foreign = foreignEntries(dir, own);
  if (!foreign.empty())
    return "is an earlier demix result, but also holds " + listed(foreign) +
           ", which demix did not write; move them out or choose another output directory";
  return "";
}

}  // namespace

bool readResultMarker(const fs::path& dir, std::vector<std::string>& files) {
  std::ifstream in(dir / kResultMarker);
  if (!in) return false;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != "demix-result" || !j.contains("files") ||
      !j["files"].is_array())
    return false;
  files.clear();
  for (const auto& f : j["files"])
    if (f.is_string()) {
      const std::string name = f.get<std::string>();
      // Only plain entries of the folder itself: a marker cannot point elsewhere.
      if (!name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos) files.push_back(name);
    }
  return true;
}

std::string resultRunId(const fs::path& dir) {
  std::ifstream in(dir / kResultMarker);
  if (!in) return "";
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != "demix-result") return "";
  return j.value("run_id", "");
}

fs::path OutputDir::normalise(const fs::path& dir, const fs::path& scenario) {
  if (dir.empty()) throw InputError("the output directory name is empty");
  std::error_code ec;
  fs::path p = fs::absolute(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "results/run/" as tab completion writes it
  // Links in the parents are resolved; the target itself is kept as named,
  // so that a link there is seen (and refused) rather than followed.
  if (p != p.root_path()) {
    const fs::path parent = fs::weakly_canonical(p.parent_path(), ec);
    if (!ec) p = parent / p.filename();
  }
  const std::string shown = dir.string();
  if (p == p.root_path()) throw InputError(shown + ": the output directory cannot be the file system's root");
  const fs::path cwd = fs::weakly_canonical(fs::current_path(), ec);
  if (isSameOrAbove(p, cwd))
    throw InputError(shown + ": the output directory is the working directory or a folder above it; "
                     "give a new folder for the results, like -o results/run-1");
  if (!scenario.empty()) {
    const fs::path home = fs::weakly_canonical(fs::absolute(scenario), ec).parent_path();
    if (isSameOrAbove(p, home))
      throw InputError(shown + ": the output directory is the scenario's own folder or a folder above it; "
                       "give a new folder for the results");
  }
  const std::string name = p.filename().string();
  if (name.find(kStagingInfix) != std::string::npos || name.find(kOldInfix) != std::string::npos)
    throw InputError(shown + ": this name is reserved for demix's staging folders");
  return p;
}

OutputDir::OutputDir(const fs::path& dir, const std::string& command, const fs::path& scenario)
    : final_(normalise(dir, scenario)), command_(command), runId_(newRunId()) {
  if (std::string why = whyNotReplaceable(final_); !why.empty()) throw InputError(final_.string() + ": " + why);
  std::error_code ec;
  fs::create_directories(final_.parent_path(), ec);
  if (ec) throw InputError(final_.parent_path().string() + ": cannot create the folder (" + ec.message() + ")");
  staging_ = final_;
  staging_ += kStagingInfix + runId_;
  if (!fs::create_directory(staging_, ec) || ec)
    throw InputError(staging_.string() + ": cannot create the staging folder (" +
                     (ec ? ec.message() : std::string("it exists")) + ")");
  lockFd_ = lockFolder(staging_);
  if (lockFd_ < 0) {
    fs::remove(staging_, ec);
    throw InputError(staging_.string() + ": cannot lock the staging folder");
  }
  writeMarker(staging_, runId_, command_, "staging", {});
  try {
    removeStaleSiblings();
  } catch (...) {
    fs::remove_all(staging_, ec);
    ::close(lockFd_);
    throw;
  }
}

void OutputDir::removeStaleSiblings() {
  const std::string prefix = final_.filename().string() + kStagingInfix;
  std::error_code ec;
  std::vector<fs::path> others;
  for (const auto& e : fs::directory_iterator(final_.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && e.path() != staging_ && e.is_directory(ec)) others.push_back(e.path());
  }
  std::sort(others.begin(), others.end());
  for (const fs::path& other : others) {
    const int fd = lockFolder(other);
    if (fd < 0)  // its run is alive (or started in the same instant: both refuse, neither writes)
      throw InputError(final_.string() + ": another demix run is writing this output directory (its staging folder " +
                       other.filename().string() + " is locked); wait for it or choose another output directory");
    std::vector<std::string> unused;
    if (readResultMarker(other, unused)) {
      const bool checkpoint = fs::exists(other / "checkpoint.h5", ec);
      fs::remove_all(other, ec);
      fmt::print(stderr, "demix: removed {}, the staging folder of an earlier run that did not finish{}\n",
                 other.string(), checkpoint ? " (with its checkpoint: this new run starts from t = 0)" : "");
    }
    ::close(fd);
  }
}

OutputDir OutputDir::resume(const fs::path& staging, const std::string& runId) {
  OutputDir d;
  // Never removed by this run, even if it fails: it holds the checkpoint
  // the user may restart from again; commit() makes it the result.
  d.kept_ = true;
  std::error_code ec;
  d.staging_ = fs::weakly_canonical(fs::absolute(staging), ec);
  const std::string name = d.staging_.filename().string();
  const std::string suffix = kStagingInfix + runId;
  if (runId.empty() || name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    throw InputError(staging.string() + ": not the staging folder of run " + runId +
                     " (a restart goes on in the folder its checkpoint was written to; was the checkpoint moved?)");
  if (resultRunId(d.staging_) != runId)
    throw InputError(staging.string() + ": its " + kResultMarker + " marker is missing or names another run than " +
                     runId);
  d.final_ = d.staging_.parent_path() / name.substr(0, name.size() - suffix.size());
  d.command_ = "run";
  d.runId_ = runId;
  d.lockFd_ = lockFolder(d.staging_);
  if (d.lockFd_ < 0)
    throw InputError(staging.string() + ": another demix run is writing this staging folder; wait for it to end");
  if (std::string why = whyNotReplaceable(d.final_); !why.empty()) throw InputError(d.final_.string() + ": " + why);
  return d;
}

OutputDir::OutputDir(OutputDir&& o) noexcept
    : final_(std::move(o.final_)), staging_(std::move(o.staging_)), command_(std::move(o.command_)),
      runId_(std::move(o.runId_)), lockFd_(o.lockFd_), committed_(o.committed_), kept_(o.kept_) {
  o.lockFd_ = -1;
  o.committed_ = true;  // the moved-from object owns nothing
}

OutputDir::~OutputDir() {
  std::error_code ec;
  if (!committed_ && !kept_ && !staging_.empty()) fs::remove_all(staging_, ec);  // all of it is this run's
  if (lockFd_ >= 0) ::close(lockFd_);
}

void OutputDir::commit() {
  std::error_code ec;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(staging_, ec))
    if (e.path().filename() != kResultMarker) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  writeMarker(staging_, runId_, command_, "complete", files);

  // Checked again: the target may have changed while the run went on.
  if (std::string why = whyNotReplaceable(final_); !why.empty()) {
    fs::path keep = final_;
    keep += ".demix-result-" + runId_;
    fs::rename(staging_, keep, ec);
    committed_ = !ec;
    throw InputError(final_.string() + ": " + why + " (it changed during the run); the new results are in " +
                     (ec ? staging_ : keep).string());
  }
  fs::path old;
  if (fs::exists(final_, ec)) {
    old = final_;
    old += kOldInfix + runId_;
    fs::rename(final_, old, ec);
    if (ec) throw InputError(final_.string() + ": cannot move the earlier result aside (" + ec.message() + ")");
  }
  fs::rename(staging_, final_, ec);
  if (ec) {
    std::error_code back;
    if (!old.empty()) fs::rename(old, final_, back);
    throw InputError(final_.string() + ": cannot move the results into place (" + ec.message() + ")");
  }
  committed_ = true;
  if (old.empty()) return;
  // The earlier result: only what its marker lists, then the marker, then the folder if empty.
  std::vector<std::string> own;
  readResultMarker(old, own);
  for (const auto& name : own) fs::remove_all(old / name, ec);
  fs::remove(old / kResultMarker, ec);
  if (!fs::remove(old, ec))
    fmt::print(stderr, "demix: kept {}: the earlier result held files demix did not write\n", old.string());
}

}  // namespace demix
