#include "demix/io/vtk_series.hpp"

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkFieldData.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>

#include <array>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "demix/analysis/fragments.hpp"
#include "demix/core/error.hpp"
#include "demix/core/file_write.hpp"
#include "demix/coupling/bond_links.hpp"
#include "demix/fem/fe_model.hpp"
#include "demix/io/vtk_output.hpp"

namespace demix {

namespace {

// A named data array of n tuples of `components` values.
template <class Array>
vtkNew<Array> namedArray(const char* name, std::size_t n, int components = 1) {
  vtkNew<Array> a;
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(vtkIdType(n));
  return a;
}
vtkNew<vtkDoubleArray> vectorArray(const char* name, std::size_t n) { return namedArray<vtkDoubleArray>(name, n, 3); }

vtkNew<vtkPoints> pointsOf(const Particles& p) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(vtkIdType(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) pts->SetPoint(vtkIdType(i), p.position[i].data());
  return pts;
}

}  // namespace

void writeParticlesVtu(const Particles& p, const std::string& path, const CohesiveLinks* links) {
  const std::size_t n = p.size();
  auto disp = vectorArray("displacement", n);
  auto vel = vectorArray("velocity", n);
  auto force = vectorArray("force", n);
  auto radius = namedArray<vtkDoubleArray>("radius", n);
  auto id = namedArray<vtkIntArray>("id", n);
  vtkNew<vtkCellArray> cells;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 u = p.position[i] - p.initialPosition[i];
    disp->SetTuple(vtkIdType(i), u.data());
    vel->SetTuple(vtkIdType(i), p.velocity[i].data());
    force->SetTuple(vtkIdType(i), p.force[i].data());
    radius->SetValue(vtkIdType(i), p.radius[i]);
    id->SetValue(vtkIdType(i), int(i));
    vtkIdType v = vtkIdType(i);
    cells->InsertNextCell(1, &v);
  }
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(pointsOf(p));
  g->SetCells(VTK_VERTEX, cells);
  if (links && links->canBreak()) {
    const std::vector<double> d = damagePerParticle(*links, n), ds = damagePerParticle(*links, n, kBrokenInShear);
    const Fragments f = findFragments(*links, p.mass), core = findFragments(*links, p.mass, kCoreLinks);
    auto damage = namedArray<vtkDoubleArray>("damage", n);
    auto shearDamage = namedArray<vtkDoubleArray>("shear_damage", n);
    auto fragment = namedArray<vtkIntArray>("fragment", n);
    auto coreFragment = namedArray<vtkIntArray>("core_fragment", n);
    for (std::size_t i = 0; i < n; ++i) {
      damage->SetValue(vtkIdType(i), d[i]);
      shearDamage->SetValue(vtkIdType(i), ds[i]);
      fragment->SetValue(vtkIdType(i), f.id[i]);
      coreFragment->SetValue(vtkIdType(i), core.id[i]);
    }
    g->GetPointData()->AddArray(damage);
    g->GetPointData()->AddArray(shearDamage);
    g->GetPointData()->AddArray(fragment);
    g->GetPointData()->AddArray(coreFragment);
  }
  for (vtkDataArray* a : {static_cast<vtkDataArray*>(disp), static_cast<vtkDataArray*>(vel),
                          static_cast<vtkDataArray*>(force), static_cast<vtkDataArray*>(radius),
                          static_cast<vtkDataArray*>(id)})
    g->GetPointData()->AddArray(a);
  g->GetPointData()->SetActiveScalars("radius");
  writeVtu(g, path, true);
}

void writePartitionVtu(const Particles& p, const std::vector<int>& owner, const std::string& path) {
  const std::size_t n = p.size();
  auto radius = namedArray<vtkDoubleArray>("radius", n);
  auto rank = namedArray<vtkIntArray>("rank", n);
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(vtkIdType(n));
  vtkNew<vtkCellArray> cells;
  for (std::size_t i = 0; i < n; ++i) {
    pts->SetPoint(vtkIdType(i), p.initialPosition[i].data());
    radius->SetValue(vtkIdType(i), p.radius[i]);
    rank->SetValue(vtkIdType(i), owner[i]);
    vtkIdType v = vtkIdType(i);
    cells->InsertNextCell(1, &v);
  }
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(pts);
  g->SetCells(VTK_VERTEX, cells);
  g->GetPointData()->AddArray(radius);
  g->GetPointData()->AddArray(rank);
  g->GetPointData()->SetActiveScalars("rank");
  writeVtu(g, path, true);
}

void writeLinksVtu(const Particles& p, const CohesiveLinks& l, const std::string& path) {
  vtkNew<vtkCellArray> cells;
  auto fn = namedArray<vtkDoubleArray>("normal_force", l.size());
  auto fs = vectorArray("tangential_force", l.size());
  // The opening D - D_init (> 0 in tension) and the normal strain it makes.
  auto opening = namedArray<vtkDoubleArray>("opening", l.size());
  auto strain = namedArray<vtkDoubleArray>("strain", l.size());
  for (std::size_t k = 0; k < l.size(); ++k) {
    vtkIdType ids[2] = {l.ends[k][0], l.ends[k][1]};
    cells->InsertNextCell(2, ids);
    fn->SetValue(vtkIdType(k), l.forces[k].normalForce);
    fs->SetTuple(vtkIdType(k), l.state[k].shearForce.data());
    const double d = (p.position[l.ends[k][1]] - p.position[l.ends[k][0]]).norm(), d0 = l.state[k].restLength;
    opening->SetValue(vtkIdType(k), d - d0);
    strain->SetValue(vtkIdType(k), (d - d0) / d0);
  }
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(pointsOf(p));
  g->SetCells(VTK_LINE, cells);
  for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{fn, fs, opening, strain}) g->GetCellData()->AddArray(a);
  if (l.canBreak()) {
    // The softening state: how far the link stretched on its softening
    // branch (0: never softened), what it dissipated, and whether it broke.
    auto broken = namedArray<vtkIntArray>("broken", l.size());
    auto stretch = namedArray<vtkDoubleArray>("softening_stretch", l.size());
    auto work = namedArray<vtkDoubleArray>("fracture_work", l.size());
    for (std::size_t k = 0; k < l.size(); ++k) {
      broken->SetValue(vtkIdType(k), l.fracture.broken[k]);
      stretch->SetValue(vtkIdType(k), l.fracture.maxStretch[k]);
      work->SetValue(vtkIdType(k), l.fracture.fractureWork[k]);
    }
    for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{broken, stretch, work}) g->GetCellData()->AddArray(a);
  }
  writeVtu(g, path, true);
}

void writeFeVtu(const FeModel& fe, const std::string& path) {
  const FeNodes& n = fe.nodes;
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(vtkIdType(n.size()));
  auto disp = vectorArray("displacement", n.size());
  auto vel = vectorArray("velocity", n.size());
  // A bar's radius on its nodes, for ParaView's Tube filter (0 elsewhere).
  auto radius = namedArray<vtkDoubleArray>("radius", n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    pts->SetPoint(vtkIdType(i), n.position[i].data());
    const Vec3 u = n.position[i] - n.initialPosition[i];
    disp->SetTuple(vtkIdType(i), u.data());
    vel->SetTuple(vtkIdType(i), n.velocity[i].data());
    radius->SetValue(vtkIdType(i), 0.0);
  }
  vtkNew<vtkStringArray> partNames;  // field data: the name of each `part` value
  partNames->SetName("part_names");
  for (const FePart& prt : fe.parts) {
    partNames->InsertNextValue(prt.name);
    if (prt.kind == FePart::Kind::Bar)
      for (int i = prt.firstNode; i < prt.firstNode + prt.nodeCount; ++i) radius->SetValue(vtkIdType(i), prt.radius);
  }
  std::size_t rigidFaces = 0;
  for (const FePart& p : fe.parts)
    if (p.kind == FePart::Kind::Rigid) rigidFaces += p.faces.size();
  const std::size_t cells = fe.beams.size() + fe.solids.size() + rigidFaces;
  auto part = namedArray<vtkIntArray>("part", cells);
  auto axial = namedArray<vtkDoubleArray>("axial_force", cells);
  auto stress = namedArray<vtkDoubleArray>("axial_stress", cells);  // bars: N / A
  auto torsion = namedArray<vtkDoubleArray>("torsion", cells);
  auto moment = namedArray<vtkDoubleArray>("bending_moment", cells);
  auto mises = namedArray<vtkDoubleArray>("von_mises", cells);
  auto plastic = namedArray<vtkDoubleArray>("plastic_strain", cells);
  auto face = namedArray<vtkDoubleArray>("face_strain", cells);
  auto broken = namedArray<vtkIntArray>("broken", cells);
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(pts);
  g->Allocate(vtkIdType(cells));
  vtkIdType c = 0;
  auto values = [&](int prt, double N, double T, double M, double s, double ep, int b, double fs = 0, double area = 0) {
    part->SetValue(c, prt);
    axial->SetValue(c, N);
    stress->SetValue(c, area > 0 ? N / area : 0.0);
    torsion->SetValue(c, T);
    moment->SetValue(c, M);
    mises->SetValue(c, s);
    plastic->SetValue(c, ep);
    face->SetValue(c, fs);
    broken->SetValue(c, b);
    ++c;
  };
  for (std::size_t k = 0; k < fe.beams.size(); ++k) {
    const vtkIdType ids[2] = {fe.beams.nodes[k][0], fe.beams.nodes[k][1]};
    g->InsertNextCell(VTK_LINE, 2, ids);
    const auto& m = fe.beams.bendingMoment[k];
    const double d = fe.sections[fe.beams.section[k]].diameter;
    values(fe.beams.part[k], fe.beams.axialForce[k], fe.beams.torsion[k], std::max(m[0], m[1]), 0,
           fe.beams.plasticStrain[k], fe.beams.broken[k], fe.beams.faceStrain[k], std::numbers::pi * d * d / 4);
  }
  for (std::size_t k = 0; k < fe.solids.size(); ++k) {
    const auto& t = fe.solids.nodes[k];
    const vtkIdType ids[4] = {t[0], t[1], t[2], t[3]};
    g->InsertNextCell(VTK_TETRA, 4, ids);
    values(fe.solids.part[k], 0, 0, 0, vonMises(fe.solids.stress[k]), fe.solids.state[k].equivalentPlastic, 0);
  }
  for (std::size_t k = 0; k < fe.parts.size(); ++k) {
    if (fe.parts[k].kind != FePart::Kind::Rigid) continue;
    for (const auto& f : fe.parts[k].faces) {
      const vtkIdType ids[3] = {f[0], f[1], f[2]};
      g->InsertNextCell(VTK_TRIANGLE, 3, ids);
      values(int(k), 0, 0, 0, 0, 0, 0);
    }
  }
  g->GetPointData()->AddArray(disp);
  g->GetPointData()->AddArray(vel);
  g->GetPointData()->AddArray(radius);
  for (vtkDataArray* a :
       std::initializer_list<vtkDataArray*>{part, axial, stress, torsion, moment, mises, plastic, face, broken})
    g->GetCellData()->AddArray(a);
  g->GetFieldData()->AddArray(partNames);
  writeVtu(g, path, true);
}

void writeBondVtu(const Particles& p, const FeModel& fe, const BondLinks& b, const std::string& path) {
  const std::size_t n = b.size();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(vtkIdType(2 * n));
  auto bar = namedArray<vtkIntArray>("bar", n);
  auto opening = namedArray<vtkDoubleArray>("opening", n);
  auto slip = namedArray<vtkDoubleArray>("slip", n);
  auto normal = namedArray<vtkDoubleArray>("normal_force", n);
  auto tangential = namedArray<vtkDoubleArray>("tangential_force", n);
  auto stress = namedArray<vtkDoubleArray>("bond_stress", n);
  auto maxSlip = namedArray<vtkDoubleArray>("max_slip", n);
  auto broken = namedArray<vtkIntArray>("normal_broken", n);
  auto released = namedArray<vtkIntArray>("released", n);
  vtkNew<vtkCellArray> cells;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& e = fe.beams.nodes[b.element[k]];
    const Vec3& a = fe.nodes.position[e[0]];
    const Vec3 onBar = a + b.parameter[k] * (fe.nodes.position[e[1]] - a);
    const Vec3& c = p.position[b.de[k]];
    pts->SetPoint(vtkIdType(2 * k), c.data());
    pts->SetPoint(vtkIdType(2 * k + 1), onBar.data());
    const vtkIdType ids[2] = {vtkIdType(2 * k), vtkIdType(2 * k + 1)};
    cells->InsertNextCell(2, ids);
    const auto id = vtkIdType(k);
    bar->SetValue(id, b.part[k]);
    opening->SetValue(id, (c - onBar).norm() - b.restDistance[k]);
    slip->SetValue(id, b.slipNow[k]);
    normal->SetValue(id, b.normalForce[k]);
    tangential->SetValue(id, b.slip[k].stress * b.area[k]);
    stress->SetValue(id, b.slip[k].stress);
    maxSlip->SetValue(id, b.slip[k].maxSlip);
    broken->SetValue(id, b.normal[k].broken);
    released->SetValue(id, b.released[k]);
  }
  vtkNew<vtkUnstructuredGrid> g;
  g->SetPoints(pts);
  g->SetCells(VTK_LINE, cells);
  for (vtkDataArray* a :
       std::initializer_list<vtkDataArray*>{bar, opening, slip, normal, tangential, stress, maxSlip, broken, released})
    g->GetCellData()->AddArray(a);
  writeVtu(g, path, true);
}

PvdSeries::PvdSeries(std::filesystem::path dir, std::string name) : dir_(std::move(dir)), name_(std::move(name)) {
  std::filesystem::create_directories(dir_ / "frames");
}

void PvdSeries::writeFrame(double time, int frame, const Particles& p, const CohesiveLinks& l, const FeModel* fe,
                           const BondLinks* bond) {
  const std::string spheres = fmt::format("frames/spheres_{:05d}.vtu", frame);
  const std::string links = fmt::format("frames/links_{:05d}.vtu", frame);
  writeParticlesVtu(p, (dir_ / spheres).string(), &l);
  writeLinksVtu(p, l, (dir_ / links).string());
  entries_.push_back({time, 0, spheres});
  entries_.push_back({time, 1, links});
  if (fe) {
    const std::string steel = fmt::format("frames/fe_{:05d}.vtu", frame);
    writeFeVtu(*fe, (dir_ / steel).string());
    entries_.push_back({time, 2, steel});
    if (bond) {
      const std::string bondFile = fmt::format("frames/bond_{:05d}.vtu", frame);
      writeBondVtu(p, *fe, *bond, (dir_ / bondFile).string());
      entries_.push_back({time, 3, bondFile});
    }
  }
  writeIndex();
}

namespace {
// The parts of a frame, in `Entry::part` order: <name>_<part>.pvd holds one.
constexpr std::array<const char*, 4> kPartNames = {"spheres", "links", "fe", "bond"};
}  // namespace

void PvdSeries::writeIndex() const {
  // dem.pvd holds every part; dem_spheres.pvd and the others one each, so
  // that ParaView shows each part under its own name.
  const auto index = [&](const std::string& file, int only) {
    std::ofstream out(dir_ / file);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const auto& e : entries_)
      if (only < 0 || e.part == only)
        out << fmt::format("    <DataSet timestep=\"{:.9g}\" part=\"{}\" name=\"{}\" file=\"{}\"/>\n", e.time,
                           only < 0 ? e.part : 0, kPartNames[std::size_t(e.part)], e.file);
    out << "  </Collection>\n</VTKFile>\n";
    out.close();
    checkWritten(out, dir_ / file);
  };
  index(name_ + ".pvd", -1);
  for (int part : partsWritten()) index(name_ + "_" + kPartNames[std::size_t(part)] + ".pvd", part);
}

std::vector<int> PvdSeries::partsWritten() const {
  std::set<int> parts;
  for (const auto& e : entries_) parts.insert(e.part);
  return {parts.begin(), parts.end()};
}

void PvdSeries::archive(StateArchive& a) {
  std::vector<double> times;
  std::vector<int> parts;
  std::string files;
  for (const auto& e : entries_) {
    times.push_back(e.time);
    parts.push_back(e.part);
    files += e.file + "\n";
  }
  a.array("times", times);
  a.array("parts", parts);
  a.text("files", files);
  if (!a.loading()) return;
  entries_.clear();
  std::istringstream in(files);
  std::string file;
  for (std::size_t k = 0; k < times.size() && std::getline(in, file); ++k) entries_.push_back({times[k], parts[k], file});
  if (entries_.size() != times.size() || times.size() != parts.size()) a.fail("files", "one file per frame part expected");
  std::set<std::string> kept;
  for (const auto& e : entries_) kept.insert(std::filesystem::path(e.file).filename().string());
  std::error_code ec;
  for (const auto& f : std::filesystem::directory_iterator(dir_ / "frames", ec))
    if (!kept.count(f.path().filename().string())) std::filesystem::remove(f.path(), ec);  // ours: in our staging folder
  writeIndex();
}

std::vector<std::string> PvdSeries::files() const {
  std::vector<std::string> f{name_ + ".pvd"};
  for (int part : partsWritten()) f.push_back(name_ + "_" + kPartNames[std::size_t(part)] + ".pvd");
  for (const auto& e : entries_) f.push_back(e.file);
  return f;
}

}  // namespace demix
