#pragma once
// One description of a store's state that serves both ways: a store lists
// its arrays and values once, in `archive(StateArchive&)`, and a checkpoint
// writer saves them or a reader restores them (io/checkpoint). Arrays are
// kept as rows of plain numbers (a Vec3 is a row of 3 doubles), so a file
// stays readable by any HDF5 tool.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace demix {

enum class ScalarKind : std::uint8_t { Float64, Int32, Int64, UInt8 };

/// How an element type is laid out as a row of scalars.
template <class T, class = void>
struct RowLayout;
template <>
struct RowLayout<double> { using Scalar = double; static constexpr ScalarKind kind = ScalarKind::Float64; static constexpr std::size_t cols = 1; };
template <>
struct RowLayout<int> { using Scalar = int; static constexpr ScalarKind kind = ScalarKind::Int32; static constexpr std::size_t cols = 1; };
template <>
struct RowLayout<long> { using Scalar = long; static constexpr ScalarKind kind = ScalarKind::Int64; static constexpr std::size_t cols = 1; };
template <>
struct RowLayout<std::uint8_t> { using Scalar = std::uint8_t; static constexpr ScalarKind kind = ScalarKind::UInt8; static constexpr std::size_t cols = 1; };
template <class T, std::size_t N>
struct RowLayout<std::array<T, N>> {
  using Scalar = typename RowLayout<T>::Scalar;
  static constexpr ScalarKind kind = RowLayout<T>::kind;
  static constexpr std::size_t cols = N * RowLayout<T>::cols;
};
template <int R, int C>
struct RowLayout<Eigen::Matrix<double, R, C>> {
  using Scalar = double;
  static constexpr ScalarKind kind = ScalarKind::Float64;
  static constexpr std::size_t cols = std::size_t(R) * C;
};
/// A struct of doubles only (LinkState, LinkForces, ...): declare it with
/// `template <> struct RowLayout<T> : DoublesRow<T> {};`.
template <class T>
struct DoublesRow {
  using Scalar = double;
  static constexpr ScalarKind kind = ScalarKind::Float64;
  static constexpr std::size_t cols = sizeof(T) / sizeof(double);
};

class StateArchive {
 public:
  virtual ~StateArchive() = default;
  /// true: values are read into the stores; false: they are saved.
  virtual bool loading() const = 0;
  /// Nested groups ("particles", "fe/nodes"); every enter has its leave.
  virtual void enter(const std::string& group) = 0;
  virtual void leave() = 0;

  template <class T>
  void array(const char* name, std::vector<T>& v) {
    using L = RowLayout<T>;
    static_assert(sizeof(T) == L::cols * sizeof(typename L::Scalar), "a row must be its scalars, without padding");
    if (loading()) {
      v.resize(rows(name, L::kind, L::cols));
      if (!v.empty()) read(name, v.data());
    } else {
      write(name, L::kind, v.size(), L::cols, v.data());
    }
  }
  template <class T>
  void value(const char* name, T& x) {
    std::vector<T> one{x};
    array(name, one);
    if (one.size() != 1) fail(name, "expected one value, found " + std::to_string(one.size()));
    x = one[0];
  }
  void flag(const char* name, bool& b) {
    std::uint8_t u = b;
    value(name, u);
    b = u != 0;
  }
  void text(const char* name, std::string& t) {
    std::vector<std::uint8_t> bytes(t.begin(), t.end());
    array(name, bytes);
    t.assign(bytes.begin(), bytes.end());
  }
  /// An array the scenario builds (initial positions, radii): saved, and
  /// on loading compared bit for bit with what the rebuilt model holds.
  template <class T>
  void constant(const char* name, const std::vector<T>& v) {
    std::vector<T> stored = v;
    array(name, stored);
    if (!loading()) return;
    if (stored.size() != v.size())
      fail(name, "holds " + std::to_string(stored.size()) + " entries, the scenario builds " + std::to_string(v.size()));
    for (std::size_t k = 0; k < v.size(); ++k)
      if (std::memcmp(&stored[k], &v[k], sizeof(T)) != 0)
        fail(name, "entry " + std::to_string(k) + " differs from the model the scenario builds now (the mesh or the "
                   "packing did not repeat: another demix or Gmsh version?)");
  }
  /// A size the loaded arrays must agree with (the store was rebuilt from the scenario).
  void expectSize(const char* name, std::size_t n) {
    long stored = long(n);
    value(name, stored);
    if (loading() && std::size_t(stored) != n)
      fail(name, "holds " + std::to_string(stored) + " entries, the scenario builds " + std::to_string(n));
  }

  /// Throws std::runtime_error naming the dataset and what is wrong.
  [[noreturn]] virtual void fail(const std::string& name, const std::string& what) = 0;

 protected:
  virtual void write(const char* name, ScalarKind kind, std::size_t rows, std::size_t cols, const void* data) = 0;
  /// Rows stored under `name`; fails if it is missing or of another kind or width.
  virtual std::size_t rows(const char* name, ScalarKind kind, std::size_t cols) = 0;
  virtual void read(const char* name, void* data) = 0;
};

/// enter() and leave() around a scope.
class ArchiveGroup {
 public:
  ArchiveGroup(StateArchive& a, const std::string& name) : a_(a) { a_.enter(name); }
  ~ArchiveGroup() { a_.leave(); }
  ArchiveGroup(const ArchiveGroup&) = delete;
  ArchiveGroup& operator=(const ArchiveGroup&) = delete;

 private:
  StateArchive& a_;
};

}  // namespace demix
