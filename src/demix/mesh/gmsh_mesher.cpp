#include "demix/mesh/gmsh_mesher.hpp"

#include <fmt/format.h>
#include <gmsh.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string_view>
#include <filesystem>
#include <numbers>
#include <fstream>
#include <map>
#include <unordered_map>

#include "demix/core/error.hpp"
#include "demix/core/file_write.hpp"
#include "demix/core/interrupt.hpp"

namespace demix {

namespace {

// Gmsh keeps global state: one session at a time, always finalized. Its
// General.NumThreads sets the process-wide OpenMP thread count, so the
// count is restored when the session ends.
class GmshSession {
 public:
  GmshSession() {
#ifdef _OPENMP
    threads_ = omp_get_max_threads();
#endif
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::option::setNumber("General.NumThreads", 1);  // deterministic meshes
    gmsh::logger::start();
  }
  ~GmshSession() {
    gmsh::finalize();
#ifdef _OPENMP
    omp_set_num_threads(threads_);
#endif
  }
  std::string lastError() {
    std::string e;
    gmsh::logger::getLastError(e);
    return e;
  }

 private:
  int threads_ = 1;
};

// Pull nodes, tets (with volume groups) and boundary triangles (with surface
// groups) of the current Gmsh model into a TetMesh.
TetMesh extractMesh(const std::string& source) {
  TetMesh mesh;
  std::vector<std::size_t> nodeTags;
  std::vector<double> coord, param;
  gmsh::model::mesh::getNodes(nodeTags, coord, param, -1, -1, true, false);
  std::unordered_map<std::size_t, int> index;
  index.reserve(nodeTags.size());
  mesh.nodes.reserve(nodeTags.size());
  for (std::size_t i = 0; i < nodeTags.size(); ++i) {
    index[nodeTags[i]] = int(mesh.nodes.size());
    mesh.nodes.emplace_back(coord[3 * i], coord[3 * i + 1], coord[3 * i + 2]);
    if (!mesh.nodes.back().allFinite())
      throw InputError(source + ": node " + std::to_string(nodeTags[i]) + " has a coordinate that is not a finite number");
  }
  auto node = [&](std::size_t tag) {
    auto it = index.find(tag);
    if (it == index.end()) throw InputError(source + ": an element refers to undefined node " + std::to_string(tag));
    return it->second;
  };

  gmsh::vectorpair physical;
  gmsh::model::getPhysicalGroups(physical);
  std::map<std::pair<int, int>, int> entityGroup;  // (dim, entity) -> physical tag (first one)
  for (auto [dim, tag] : physical) {
    if (dim != 2 && dim != 3) continue;
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    mesh.groups.push_back({dim, tag, name});
    std::vector<int> entities;
    gmsh::model::getEntitiesForPhysicalGroup(dim, tag, entities);
    for (int e : entities) entityGroup.try_emplace({dim, e}, tag);
  }
  auto groupOf = [&](int dim, int e) {
    auto it = entityGroup.find({dim, e});
    return it == entityGroup.end() ? 0 : it->second;
  };

  gmsh::vectorpair volumes, surfaces;
  gmsh::model::getEntities(volumes, 3);
  for (auto [dim, ent] : volumes) {
    std::vector<std::size_t> elems, conn;
    gmsh::model::mesh::getElementsByType(4, elems, conn, ent);
    int g = groupOf(3, ent);
    for (std::size_t i = 0; i + 3 < conn.size(); i += 4) {
      mesh.tets.push_back({node(conn[i]), node(conn[i + 1]), node(conn[i + 2]), node(conn[i + 3])});
      mesh.tetGroup.push_back(g);
      mesh.tetTag.push_back(elems[i / 4]);
    }
  }
  gmsh::model::getEntities(surfaces, 2);
  for (auto [dim, ent] : surfaces) {
    int g = groupOf(2, ent);
    if (g == 0) continue;
    std::vector<std::size_t> elems, conn;
    gmsh::model::mesh::getElementsByType(2, elems, conn, ent);
    for (std::size_t i = 0; i + 2 < conn.size(); i += 3) {
      mesh.boundaryFaces.push_back({node(conn[i]), node(conn[i + 1]), node(conn[i + 2])});
      mesh.faceGroup.push_back(g);
    }
  }
  // Drop nodes used by no tet (e.g. geometry points), keeping order.
  std::vector<int> remap(mesh.nodes.size(), -1);
  for (auto& q : mesh.tets)
    for (int n : q) remap[n] = 0;
  std::vector<Vec3> used;
  for (std::size_t i = 0; i < remap.size(); ++i)
    if (remap[i] == 0) {
      remap[i] = int(used.size());
      used.push_back(mesh.nodes[i]);
    }
  mesh.nodes = std::move(used);
  for (auto& q : mesh.tets)
    for (int& n : q) n = remap[n];
  std::vector<std::array<int, 3>> faces;
  std::vector<int> tags;
  for (std::size_t i = 0; i < mesh.boundaryFaces.size(); ++i) {
    auto f = mesh.boundaryFaces[i];
    if (remap[f[0]] < 0 || remap[f[1]] < 0 || remap[f[2]] < 0) continue;
    faces.push_back({remap[f[0]], remap[f[1]], remap[f[2]]});
    tags.push_back(mesh.faceGroup[i]);
  }
  mesh.boundaryFaces = std::move(faces);
  mesh.faceGroup = std::move(tags);
  mesh.finalize(source);
  return mesh;
}

void nameSurfaces(const std::vector<std::pair<std::string, std::vector<int>>>& named) {
  int tag = 1;
  for (const auto& [name, ents] : named) {
    if (ents.empty()) continue;
    gmsh::model::addPhysicalGroup(2, ents, tag);
    gmsh::model::setPhysicalName(2, tag, name);
    ++tag;
  }
}

}  // namespace

double ShapeSpec::referenceLength() const {
  switch (kind) {
    case ShapeKind::Box: return size.minCoeff();
    case ShapeKind::Cylinder: return std::min(diameter, length);
    case ShapeKind::HalfCylinder: return std::min(0.5 * diameter, length);
    case ShapeKind::NotchedPlate: return std::min({width, height, thickness});
  }
  return 0;
}

double ShapeSpec::volume() const {
  const double disc = std::numbers::pi / 4 * diameter * diameter;
  switch (kind) {
    case ShapeKind::Box: return size.prod();
    case ShapeKind::Cylinder: {
      // The rounded rim takes off a ring of section r^2 (1 - pi/4), whose
      // centroid lies 0.2234 r in from the sharp edge (Pappus).
      const double r = edgeRadius, c = r * (10 - 3 * std::numbers::pi) / (12 - 3 * std::numbers::pi);
      return disc * length - 2 * std::numbers::pi * (0.5 * diameter - c) * r * r * (1 - std::numbers::pi / 4);
    }
    case ShapeKind::HalfCylinder: return 0.5 * disc * length;
    case ShapeKind::NotchedPlate: return (width * height - 2 * notchDepth * notchWidth) * thickness;
  }
  return 0;
}

double ShapeSpec::largestExtent() const {
  switch (kind) {
    case ShapeKind::Box: return size.maxCoeff();
    case ShapeKind::Cylinder:
    case ShapeKind::HalfCylinder: return std::max(diameter, length);
    case ShapeKind::NotchedPlate: return std::max({width, height, thickness});
  }
  return 0;
}

TetMesh meshShape(const ShapeSpec& s, double h) {
  if (!(h > 0)) throw InputError("element size must be positive, got " + std::to_string(h));
  GmshSession session;
  gmsh::model::add("demix");
  namespace occ = gmsh::model::occ;
  int vol = 0;
  if (s.kind == ShapeKind::Box) {
    vol = occ::addBox(0, 0, 0, s.size.x(), s.size.y(), s.size.z());
  } else if (s.kind == ShapeKind::Cylinder) {
    vol = occ::addCylinder(0, 0, 0, 0, 0, s.length, 0.5 * s.diameter);
    if (s.edgeRadius > 0) {
      if (!(s.edgeRadius < 0.5 * s.diameter && s.edgeRadius < s.length))
        throw InputError("a cylinder's edge radius must be smaller than its radius and its length");
      // The rim of the z = 0 face: the one curve lying in that plane.
      occ::synchronize();
      gmsh::vectorpair faces, curves;
      gmsh::model::getBoundary({{3, vol}}, faces, false, false, false);
      gmsh::model::getBoundary(faces, curves, false, false, false);
      std::vector<int> rim;
      for (auto [dim, c] : curves) {
        if (dim != 1) continue;
        double x0, y0, z0, x1, y1, z1;
        gmsh::model::getBoundingBox(1, c, x0, y0, z0, x1, y1, z1);
        c = std::abs(c);
        if (std::abs(z0) < 1e-6 && std::abs(z1) < 1e-6 && std::find(rim.begin(), rim.end(), c) == rim.end())
          rim.push_back(c);
      }
      gmsh::vectorpair out;
      occ::fillet({vol}, rim, {s.edgeRadius}, out);
      vol = out.at(0).second;
    }
  } else if (s.kind == ShapeKind::HalfCylinder) {
    const int whole = occ::addCylinder(0, 0, 0, 0, 0, s.length, 0.5 * s.diameter);
    const int half = occ::addBox(-s.diameter, 0, -s.length, 2 * s.diameter, s.diameter, 3 * s.length);
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> map;
    occ::intersect({{3, whole}}, {{3, half}}, out, map);
    vol = out.at(0).second;
  } else {
    if (!(s.notchDepth > 0 && 2 * s.notchDepth < s.width && s.notchWidth > 0 && s.notchWidth < s.height))
      throw InputError("notched plate: notches must be shallower than half the width and narrower than the height");
    int plate = occ::addBox(0, 0, 0, s.width, s.height, s.thickness);
    double y0 = 0.5 * (s.height - s.notchWidth);
    int n1 = occ::addBox(-s.width, y0, -s.thickness, s.width + s.notchDepth, s.notchWidth, 3 * s.thickness);
    int n2 = occ::addBox(s.width - s.notchDepth, y0, -s.thickness, s.width + s.notchDepth, s.notchWidth,
                         3 * s.thickness);
    gmsh::vectorpair out;
    std::vector<gmsh::vectorpair> map;
    occ::cut({{3, plate}}, {{3, n1}, {3, n2}}, out, map);
    vol = out.at(0).second;
  }
  occ::synchronize();
  gmsh::model::addPhysicalGroup(3, {vol}, 1);
  gmsh::model::setPhysicalName(3, 1, "concrete");

  // Name boundary surfaces by where their centre of mass lies.
  gmsh::vectorpair faces;
  gmsh::model::getBoundary({{3, vol}}, faces, false, false, false);
  Box3 box;
  {
    double x0, y0, z0, x1, y1, z1;
    gmsh::model::getBoundingBox(3, vol, x0, y0, z0, x1, y1, z1);
    box.lo = {x0, y0, z0};
    box.hi = {x1, y1, z1};
  }
  // OCC pads bounding boxes by its confusion tolerance (1e-7): compare loosely.
  double tol = 1e-4 * box.size().minCoeff();
  std::vector<std::pair<std::string, std::vector<int>>> named;
  auto add = [&](const std::string& n, int e) {
    for (auto& [name, ents] : named)
      if (name == n) return ents.push_back(e);
    named.push_back({n, {e}});
  };
  for (auto [dim, f] : faces) {
    f = std::abs(f);
    double cx, cy, cz;
    occ::getCenterOfMass(2, f, cx, cy, cz);
    Vec3 c{cx, cy, cz};
    if (s.kind == ShapeKind::Cylinder || s.kind == ShapeKind::HalfCylinder) {
      const bool flat = s.kind == ShapeKind::HalfCylinder && std::abs(c.y()) < tol;
      add(flat ? "flat" : std::abs(c.z() - box.lo.z()) < tol ? "bottom" : std::abs(c.z() - box.hi.z()) < tol ? "top" : "side", f);
      continue;
    }
    static const char* lo[3] = {"xmin", "ymin", "zmin"};
    static const char* hi[3] = {"xmax", "ymax", "zmax"};
    std::string name = "notch";
    for (int a = 0; a < 3; ++a) {
      if (std::abs(c[a] - box.lo[a]) < tol) name = lo[a];
      if (std::abs(c[a] - box.hi[a]) < tol) name = hi[a];
    }
    add(name, f);
  }
  nameSurfaces(named);

  gmsh::option::setNumber("Mesh.MeshSizeMax", h);
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.0);
  // Gmsh's default size at geometry points (a tenth of the model size)
  // would cap coarse meshes; the element size alone decides.
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  const bool round = s.kind == ShapeKind::Cylinder || s.kind == ShapeKind::HalfCylinder;
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", round ? 12 : 0);
  gmsh::option::setNumber("Mesh.Optimize", 1);
  if (s.structured && s.kind == ShapeKind::Box) {
    // Transfinite: every edge cut into pieces no longer than h.
    gmsh::vectorpair curves;
    gmsh::model::getEntities(curves, 1);
    for (auto [dim, c] : curves) {
      double x0, y0, z0, x1, y1, z1;
      gmsh::model::getBoundingBox(1, c, x0, y0, z0, x1, y1, z1);
      const double len = Vec3(x1 - x0, y1 - y0, z1 - z0).maxCoeff();
      // (OCC pads the box by its tolerance, 1e-7 m: round loosely.)
      gmsh::model::mesh::setTransfiniteCurve(c, 1 + std::max(1, int(std::ceil(len / h - 1e-3))));
    }
    for (auto [dim, f] : faces) gmsh::model::mesh::setTransfiniteSurface(std::abs(f));
    gmsh::model::mesh::setTransfiniteVolume(vol);
  }
  try {
    gmsh::model::mesh::generate(3);
  } catch (...) {
    throw InputError("gmsh could not mesh the shape: " + session.lastError());
  }
  TetMesh mesh = extractMesh("built-in shape");
  // Shapes cut by OCC booleans (and filleted) come out numbered differently
  // from run to run; the others repeat as they are (and keep their validated packings).
  if (s.kind == ShapeKind::NotchedPlate || s.kind == ShapeKind::HalfCylinder || s.edgeRadius > 0)
    mesh.sortCanonically();
  return mesh;
}

namespace {

TetMesh readGmshFileHere(const std::string& path) {
  GmshSession session;
  try {
    gmsh::open(path);
  } catch (...) {
    const std::string why = session.lastError();
    throw InputError(path + ": not a readable Gmsh mesh" + (why.empty() ? std::string(" (Gmsh gave no reason)") : " (" + why + ")"));
  }
  std::string err = session.lastError();
  if (!err.empty()) throw InputError(path + ": not a readable Gmsh mesh (" + err + ")");
  return extractMesh(path);
}

// A finalized mesh through a pipe, from the reading child to its parent.
template <class T>
void put(std::string& out, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out.append(reinterpret_cast<const char*>(v.data()), n * sizeof(T));
}
template <class T>
void take(std::string_view& in, std::vector<T>& v) {
  std::uint64_t n = 0;
  if (in.size() < sizeof n) throw std::runtime_error("truncated mesh from the reading process");
  std::memcpy(&n, in.data(), sizeof n);
  in.remove_prefix(sizeof n);
  if (n > in.size() / sizeof(T)) throw std::runtime_error("truncated mesh from the reading process");
  v.resize(n);
  std::memcpy(static_cast<void*>(v.data()), in.data(), n * sizeof(T));
  in.remove_prefix(n * sizeof(T));
}

std::string serialise(const TetMesh& m) {
  std::string out;
  put(out, m.nodes);
  put(out, m.tets);
  put(out, m.tetGroup);
  put(out, m.tetTag);
  put(out, m.boundaryFaces);
  put(out, m.faceGroup);
  std::vector<int> dims, tags;
  std::vector<char> names;
  for (const auto& g : m.groups) {
    dims.push_back(g.dim);
    tags.push_back(g.tag);
    names.insert(names.end(), g.name.begin(), g.name.end());
    names.push_back('\0');
  }
  put(out, dims);
  put(out, tags);
  put(out, names);
  return out;
}

TetMesh deserialise(std::string_view in) {
  TetMesh m;
  take(in, m.nodes);
  take(in, m.tets);
  take(in, m.tetGroup);
  take(in, m.tetTag);
  take(in, m.boundaryFaces);
  take(in, m.faceGroup);
  std::vector<int> dims, tags;
  std::vector<char> names;
  take(in, dims);
  take(in, tags);
  take(in, names);
  std::size_t at = 0;
  for (std::size_t g = 0; g < dims.size() && g < tags.size(); ++g) {
    std::string name(names.data() + at);
    at += name.size() + 1;
    m.groups.push_back({dims[g], tags[g], name});
  }
  return m;
}

}  // namespace

TetMesh readGmshFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path + ": mesh file not found");
  if (!std::ifstream(path).good()) throw InputError(path + ": mesh file cannot be read");
  // Gmsh's reader can crash on a damaged file (a null pointer in
  // _associateEntityWithMeshVertices on a bad node count, found by
  // fuzz/fuzz_msh): it reads in a child process, and a crash there is a
  // clear error here instead of the end of the run.
  int fds[2];
  if (pipe(fds) != 0) return readGmshFileHere(path);
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return readGmshFileHere(path);
  }
  if (pid == 0) {
    ::close(fds[0]);
    std::string out;
    try {
      out = "M" + serialise(readGmshFileHere(path));
    } catch (const InputError& e) {
      out = std::string("E") + e.what();
    } catch (const std::exception& e) {
      out = std::string("X") + e.what();
    }
    for (std::size_t at = 0; at < out.size();) {
      const ssize_t n = ::write(fds[1], out.data() + at, out.size() - at);
      if (n <= 0) _exit(1);
      at += std::size_t(n);
    }
    _exit(0);
  }
  ::close(fds[1]);
  std::string in;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n > 0) in.append(buf, std::size_t(n));
    else if (n == 0 || errno != EINTR) break;
  }
  ::close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw InputError(fmt::format("{}: Gmsh crashed reading this file ({}): it is damaged, or not a mesh Gmsh can read; "
                                 "open it in Gmsh to see where",
                                 path, strsignal(WTERMSIG(status))));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || in.empty())
    throw InputError(path + ": the mesh could not be read (the reading process failed)");
  if (in[0] == 'E') throw InputError(in.substr(1));
  if (in[0] == 'X')  // Gmsh threw on the file (bad_alloc on a huge count, ...): still the file's fault
    throw InputError(path + ": Gmsh could not read this file (" + in.substr(1) + "): it is damaged, or not a mesh Gmsh can read");
  checkInterrupt();
  return deserialise(std::string_view(in).substr(1));
}

void writeGmshFile(const TetMesh& mesh, const std::string& path, bool binary) {
  GmshSession session;
  gmsh::model::add("demix");
  // One discrete volume per physical volume group, one discrete surface per
  // surface group, so that groups survive the round trip.
  std::map<int, std::vector<std::size_t>> tetsOf, facesOf;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) tetsOf[mesh.tetGroup[t]].push_back(t);
  for (std::size_t f = 0; f < mesh.boundaryFaces.size(); ++f)
    if (mesh.faceGroup[f] != 0) facesOf[mesh.faceGroup[f]].push_back(f);
  std::vector<std::size_t> nodeTags(mesh.nodes.size());
  std::vector<double> coord;
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i) {
    nodeTags[i] = i + 1;
    coord.insert(coord.end(), {mesh.nodes[i].x(), mesh.nodes[i].y(), mesh.nodes[i].z()});
  }
  std::size_t elemTag = 1;
  int entity = 1;
  bool nodesAdded = false;
  for (auto& [g, list] : tetsOf) {
    gmsh::model::addDiscreteEntity(3, entity);
    if (!nodesAdded) {
      gmsh::model::mesh::addNodes(3, entity, nodeTags, coord);
      nodesAdded = true;
    }
    std::vector<std::size_t> tags, conn;
    for (auto t : list) {
      tags.push_back(elemTag++);
      for (int n : mesh.tets[t]) conn.push_back(std::size_t(n) + 1);
    }
    gmsh::model::mesh::addElementsByType(entity, 4, tags, conn);
    if (g != 0) {
      gmsh::model::addPhysicalGroup(3, {entity}, g);
      gmsh::model::setPhysicalName(3, g, mesh.groupName(3, g));
    }
    ++entity;
  }
  int sEntity = 1;
  for (auto& [g, list] : facesOf) {
    gmsh::model::addDiscreteEntity(2, sEntity);
    std::vector<std::size_t> tags, conn;
    for (auto f : list) {
      tags.push_back(elemTag++);
      for (int n : mesh.boundaryFaces[f]) conn.push_back(std::size_t(n) + 1);
    }
    gmsh::model::mesh::addElementsByType(sEntity, 2, tags, conn);
    gmsh::model::addPhysicalGroup(2, {sEntity}, g);
    gmsh::model::setPhysicalName(2, g, mesh.groupName(2, g));
    ++sEntity;
  }
  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::option::setNumber("Mesh.Binary", binary ? 1 : 0);
  if (tetsOf.count(0)) gmsh::option::setNumber("Mesh.SaveAll", 1);  // keep tets outside any group
  try {
    gmsh::write(path);
  } catch (...) {  // a full disk, a folder that went away
    throwWriteError(path, errno);
  }
}

}  // namespace demix
