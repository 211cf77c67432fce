// TetViz kernel: zero-copy views over a tetrahedral complex, and an owned mesh.
//
// A tetrahedral complex (thesis section 1.3) is a set of points, a set of
// tetrahedra given by four point ids each, and a scalar field sampled at the
// points and interpolated linearly inside each tetrahedron. The views below
// point into memory owned elsewhere (a vtkPoints array, a vtkCellArray's
// connectivity, a vtkDataArray) and never copy it.
//
// Orientation convention (the same as VTK_TETRA): a tetrahedron (p0,p1,p2,p3)
// is positive when det[p1-p0, p2-p0, p3-p0] > 0, i.e. the triangle (p0,p1,p2)
// seen from p3 is counter-clockwise.
#pragma once

#include "tetviz/Core.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace tetviz
{

/// Element types a view may point to.
enum class ValueType : std::uint8_t
{
  Float32,
  Float64,
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64
};

const char* valueTypeName(ValueType t);

template <class T>
constexpr ValueType valueTypeOf()
{
  if constexpr (std::is_same_v<T, float>)
    return ValueType::Float32;
  else if constexpr (std::is_same_v<T, double>)
    return ValueType::Float64;
  else if constexpr (std::is_same_v<T, std::int8_t> || std::is_same_v<T, signed char> ||
    (std::is_same_v<T, char> && std::is_signed_v<char>))
    return ValueType::Int8;
  else if constexpr (std::is_same_v<T, std::uint8_t> || (std::is_same_v<T, char> && !std::is_signed_v<char>))
    return ValueType::UInt8;
  else if constexpr (std::is_same_v<T, std::int16_t>)
    return ValueType::Int16;
  else if constexpr (std::is_same_v<T, std::uint16_t>)
    return ValueType::UInt16;
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return ValueType::Int32;
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return ValueType::UInt32;
  else if constexpr (std::is_same_v<T, std::int64_t> || std::is_same_v<T, long long>)
    return ValueType::Int64;
  else if constexpr (std::is_same_v<T, std::uint64_t> || std::is_same_v<T, unsigned long long>)
    return ValueType::UInt64;
  else
    static_assert(sizeof(T) == 0, "unsupported element type");
}

/// Calls f(static_cast<const T*>(p)) with the T matching `type`: the way hot
/// loops get a typed pointer once instead of switching per element.
template <class F>
decltype(auto) dispatchValueType(ValueType type, const void* p, F&& f)
{
  switch (type)
  {
    case ValueType::Float32:
      return f(static_cast<const float*>(p));
    case ValueType::Float64:
      return f(static_cast<const double*>(p));
    case ValueType::Int8:
      return f(static_cast<const std::int8_t*>(p));
    case ValueType::UInt8:
      return f(static_cast<const std::uint8_t*>(p));
    case ValueType::Int16:
      return f(static_cast<const std::int16_t*>(p));
    case ValueType::UInt16:
      return f(static_cast<const std::uint16_t*>(p));
    case ValueType::Int32:
      return f(static_cast<const std::int32_t*>(p));
    case ValueType::UInt32:
      return f(static_cast<const std::uint32_t*>(p));
    case ValueType::Int64:
      return f(static_cast<const std::int64_t*>(p));
    case ValueType::UInt64:
    default:
      return f(static_cast<const std::uint64_t*>(p));
  }
}

/// Points: `count` xyz triples of float or double, contiguous.
struct PointsView
{
  const void* data = nullptr;
  ValueType type = ValueType::Float64; // Float32 or Float64 only
  Id count = 0;

  PointsView() = default;
  PointsView(const double* xyz, Id n)
    : data(xyz)
    , type(ValueType::Float64)
    , count(n)
  {
  }
  PointsView(const float* xyz, Id n)
    : data(xyz)
    , type(ValueType::Float32)
    , count(n)
  {
  }

  double coord(Id i, int c) const
  {
    return this->type == ValueType::Float32 ? static_cast<double>(static_cast<const float*>(this->data)[3 * i + c])
                                            : static_cast<const double*>(this->data)[3 * i + c];
  }
  std::array<double, 3> operator[](Id i) const { return { coord(i, 0), coord(i, 1), coord(i, 2) }; }
  Id size() const { return this->count; }
};

/// Tetrahedra: `count` quadruples of point ids, contiguous (a vtkCellArray's
/// connectivity array when every cell is a tetrahedron).
struct TetsView
{
  const Id* data = nullptr;
  Id count = 0;

  TetsView() = default;
  TetsView(const Id* ids, Id n)
    : data(ids)
    , count(n)
  {
  }
  const Id* operator[](Id t) const { return this->data + 4 * t; }
  Id size() const { return this->count; }
};

/// Scalars: one value per point, of any arithmetic ValueType, read with a
/// stride (number of components) and a component offset, so one component of
/// a multi-component VTK array is viewed without a copy.
struct ScalarView
{
  const void* data = nullptr;
  ValueType type = ValueType::Float64;
  Id count = 0;
  int stride = 1;    // number of components in the underlying array
  int component = 0; // which component

  ScalarView() = default;
  template <class T>
  ScalarView(const T* values, Id n, int numComponents = 1, int comp = 0)
    : data(values)
    , type(valueTypeOf<T>())
    , count(n)
    , stride(numComponents)
    , component(comp)
  {
  }

  bool empty() const { return this->data == nullptr || this->count == 0; }
  Id size() const { return this->count; }
  double operator[](Id i) const
  {
    const Id k = i * this->stride + this->component;
    return dispatchValueType(this->type, this->data, [k](auto* p) { return static_cast<double>(p[k]); });
  }
  /// f(p, stride, component) with the typed pointer.
  template <class F>
  decltype(auto) visit(F&& f) const
  {
    return dispatchValueType(
      this->type, this->data, [&](auto* p) -> decltype(auto) { return f(p, this->stride, this->component); });
  }
};

/// A tetrahedral complex seen without copying.
struct MeshView
{
  PointsView points;
  TetsView tets;
  ScalarView scalars; // may be empty

  Id numberOfPoints() const { return this->points.count; }
  Id numberOfTets() const { return this->tets.count; }
  bool hasScalars() const { return !this->scalars.empty(); }
  std::array<double, 3> point(Id i) const { return this->points[i]; }
  /// The four corner positions of tet t.
  std::array<std::array<double, 3>, 4> corners(Id t) const
  {
    const Id* v = this->tets[t];
    return { this->points[v[0]], this->points[v[1]], this->points[v[2]], this->points[v[3]] };
  }
  /// Throws tetviz::Error when a tet references a point out of range or the
  /// scalars do not have one value per point.
  void checkIndices() const;
};

/// An owned tetrahedral complex, for algorithms that create or change
/// connectivity (splitting, Delaunay, TetGen, repair, simplification).
struct TetMesh
{
  std::vector<double> points;  // 3 per point
  std::vector<Id> tets;        // 4 per tet
  std::vector<double> scalars; // 0 or 1 per point

  Id numberOfPoints() const { return static_cast<Id>(this->points.size() / 3); }
  Id numberOfTets() const { return static_cast<Id>(this->tets.size() / 4); }
  Id addPoint(double x, double y, double z)
  {
    this->points.push_back(x);
    this->points.push_back(y);
    this->points.push_back(z);
    return this->numberOfPoints() - 1;
  }
  void addTet(Id a, Id b, Id c, Id d)
  {
    this->tets.push_back(a);
    this->tets.push_back(b);
    this->tets.push_back(c);
    this->tets.push_back(d);
  }
  MeshView view() const
  {
    MeshView v;
    v.points = PointsView(this->points.data(), this->numberOfPoints());
    v.tets = TetsView(this->tets.data(), this->numberOfTets());
    if (!this->scalars.empty())
    {
      v.scalars = ScalarView(this->scalars.data(), static_cast<Id>(this->scalars.size()));
    }
    return v;
  }
};

/// Local numbering inside a tetrahedron.
/// Face f is opposite vertex f; kTetFace[f] lists its vertices so that the
/// face normal (right-hand rule) points out of a positive tetrahedron.
inline constexpr int kTetFace[4][3] = { { 1, 2, 3 }, { 0, 3, 2 }, { 0, 1, 3 }, { 0, 2, 1 } };
/// The six edges, in the order used for global edge ids (EdgeTable::tetEdges).
inline constexpr int kTetEdge[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };

} // namespace tetviz
