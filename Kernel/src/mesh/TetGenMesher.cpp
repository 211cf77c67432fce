// Quality tetrahedral meshing of a closed triangulated surface with TetGen
// 1.5 (libtet): tetgenio in/out, tetrahedralize() with the switches
// "p179.999999zJQ" + q<ratio> + a<volume>.
//
// The surface is checked before TetGen sees it (empty, bad ids, NaN, repeated
// ids, duplicate positions, boundary and non-manifold edges), TetGen's error
// codes (it throws an int) become tetviz::Error, and the output tets are
// checked with the exact orientation predicate and made positive.
// TetGen's error path in libtet 1.5.0 crashes on its own (double free); see
// TetGenTerminate.cpp for the replacement of terminatetetgen() that fixes it.
#include "tetviz/mesh/TetGenMesher.h"

#include "tetviz/mesh/Geometry.h"

#include <tetgen.h>

#include <dlfcn.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>
#include <locale>
#include <mutex>
#include <new>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace tetviz
{
namespace
{
// TetGen keeps its predicate filters (set from each input's bounding box) in
// global variables: one call at a time.
std::mutex& tetgenMutex()
{
  static std::mutex mutex;
  return mutex;
}

std::string tetgenErrorText(int code);

/// Is TetGen's terminatetetgen() bound to our definition (TetGenTerminate.cpp)?
/// The symbol TetGen's PLT resolves to is the first one in the lookup scope,
/// which is what a default-visibility reference from the kernel resolves to
/// as well; dladdr tells which library defines it.
bool terminateInterposed()
{
  static const bool interposed = []() {
    void* sym = dlsym(RTLD_DEFAULT, "_Z15terminatetetgenP10tetgenmeshi");
    Dl_info mine{}, found{};
    // A function with internal linkage: its address is in the kernel for sure
    // (an exported variable may be copy-relocated into the executable).
    if (dladdr(reinterpret_cast<void*>(&tetgenErrorText), &mine) == 0)
    {
      return false;
    }
    if (sym == nullptr)
    {
      // The kernel lives in a dlopen'ed local group (e.g. Python): TetGen,
      // a dependency of the kernel, is searched after it.
      return true;
    }
    if (dladdr(sym, &found) == 0)
    {
      return false;
    }
    return found.dli_fbase == mine.dli_fbase;
  }();
  return interposed;
}

std::string tetgenErrorText(int code)
{
  switch (code)
  {
    case 1:
      return "TetGen ran out of memory";
    case 2:
      return "TetGen hit an internal error";
    case 3:
      return "the surface self-intersects";
    case 4:
      return "the surface has a feature smaller than TetGen's tolerance (very close points or edges)";
    case 5:
      return "the surface has two very close, nearly coincident facets";
    case 10:
      return "TetGen rejected the input as invalid";
    default:
      return "TetGen failed with error code " + std::to_string(code);
  }
}

std::string formatNumber(double v)
{
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(17);
  s << v;
  return s.str();
}

/// Fills a tetgenio with the surface as a piecewise linear complex (one
/// triangular facet per triangle). tetgenio's destructor frees it all.
void fillInput(const SurfaceView& surface, tetgenio& in)
{
  const Id np = surface.points.count;
  const Id nt = surface.numberOfTriangles;
  in.firstnumber = 0;
  in.mesh_dim = 3;
  in.numberofpoints = static_cast<int>(np);
  in.pointlist = new REAL[static_cast<size_t>(3 * np)];
  for (Id i = 0; i < np; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      in.pointlist[3 * i + c] = surface.points.coord(i, c);
    }
  }
  in.numberoffacets = static_cast<int>(nt);
  in.facetlist = new tetgenio::facet[static_cast<size_t>(nt)];
  for (Id t = 0; t < nt; ++t)
  {
    tetgenio::facet& f = in.facetlist[t];
    f.numberofpolygons = 1;
    f.polygonlist = new tetgenio::polygon[1];
    f.numberofholes = 0;
    f.holelist = nullptr;
    tetgenio::polygon& p = f.polygonlist[0];
    p.numberofvertices = 3;
    p.vertexlist = new int[3];
    for (int k = 0; k < 3; ++k)
    {
      p.vertexlist[k] = static_cast<int>(surface.triangles[3 * t + k]);
    }
  }
}

/// Runs TetGen; returns 0 or the error code TetGen threw.
int runTetGen(const std::string& switches, tetgenio& in, tetgenio& out)
{
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  std::lock_guard<std::mutex> lock(tetgenMutex());
  try
  {
    tetrahedralize(sw.data(), &in, &out);
  }
  catch (int code)
  {
    return code;
  }
  catch (const std::bad_alloc&)
  {
    return 1;
  }
  return 0;
}

/// Number of surface triangles TetGen's -d finds intersecting, or -1.
Id countIntersectingTriangles(tetgenio& in)
{
  tetgenio out;
  if (runTetGen("pdzQ", in, out) != 0)
  {
    return -1;
  }
  return out.numberoftrifaces;
}

/// The checks TetGen needs and does not report clearly.
void checkSurface(const SurfaceView& s, const Monitor& m)
{
  const Id np = s.points.count;
  const Id nt = s.numberOfTriangles;
  if (np == 0 || nt == 0 || s.points.data == nullptr || s.triangles == nullptr)
  {
    throw Error("TetGen: the surface is empty (" + std::to_string(np) + " points, " + std::to_string(nt) +
      " triangles)");
  }
  if (nt < 4)
  {
    throw Error("TetGen: surface is not closed: " + std::to_string(nt) + " triangles cannot enclose a volume");
  }
  if (np >= INT_MAX / 4 || nt >= INT_MAX / 4)
  {
    throw Error("TetGen: the surface is too large for TetGen's 32-bit indices");
  }
  for (Id i = 0; i < np; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (!std::isfinite(s.points.coord(i, c)))
      {
        throw Error("TetGen: surface point " + std::to_string(i) + " has a NaN or infinite coordinate");
      }
    }
  }
  // Edges as (min, max, forward?) triples.
  struct HalfEdge
  {
    Id a, b;
    bool forward;
    bool operator<(const HalfEdge& o) const { return std::tie(a, b, forward) < std::tie(o.a, o.b, o.forward); }
  };
  std::vector<HalfEdge> edges;
  edges.reserve(static_cast<size_t>(3 * nt));
  std::vector<char> used(static_cast<size_t>(np), 0);
  for (Id t = 0; t < nt; ++t)
  {
    const Id* v = s.triangles + 3 * t;
    for (int k = 0; k < 3; ++k)
    {
      if (v[k] < 0 || v[k] >= np)
      {
        throw Error("TetGen: triangle " + std::to_string(t) + " refers to point " + std::to_string(v[k]) +
          ", out of range [0, " + std::to_string(np) + ")");
      }
      used[static_cast<size_t>(v[k])] = 1;
    }
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2])
    {
      throw Error("TetGen: triangle " + std::to_string(t) + " repeats a point (degenerate triangle)");
    }
    for (int k = 0; k < 3; ++k)
    {
      const Id a = v[k], b = v[(k + 1) % 3];
      edges.push_back(a < b ? HalfEdge{ a, b, true } : HalfEdge{ b, a, false });
    }
  }
  m.checkAbort();

  // Points at exactly the same position (they make the surface look open by
  // ids, and TetGen would merge them and renumber).
  Id duplicates = 0;
  {
    std::vector<Id> order(static_cast<size_t>(np));
    for (Id i = 0; i < np; ++i)
    {
      order[static_cast<size_t>(i)] = i;
    }
    auto key = [&s](Id i) { return s.points[i]; };
    std::sort(order.begin(), order.end(), [&](Id x, Id y) { return key(x) < key(y); });
    for (size_t k = 1; k < order.size(); ++k)
    {
      if (key(order[k]) == key(order[k - 1]))
      {
        ++duplicates;
      }
    }
  }

  std::sort(edges.begin(), edges.end());
  Id boundary = 0, nonManifold = 0, inconsistent = 0;
  for (size_t i = 0; i < edges.size();)
  {
    size_t j = i;
    Id forward = 0;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b)
    {
      forward += edges[j].forward ? 1 : 0;
      ++j;
    }
    const Id count = static_cast<Id>(j - i);
    if (count == 1)
    {
      ++boundary;
    }
    else if (count > 2)
    {
      ++nonManifold;
    }
    else if (forward != 1)
    {
      ++inconsistent;
    }
    i = j;
  }
  const std::string dupHint = duplicates > 0
    ? " (" + std::to_string(duplicates) + " points duplicate the position of another: merge them first)"
    : std::string();
  if (boundary > 0)
  {
    throw Error("TetGen: surface is not closed: " + std::to_string(boundary) + " boundary edges" + dupHint);
  }
  if (nonManifold > 0)
  {
    throw Error("TetGen: surface is not manifold: " + std::to_string(nonManifold) +
      " edges are shared by more than two triangles" + dupHint);
  }
  if (duplicates > 0)
  {
    throw Error("TetGen: " + std::to_string(duplicates) +
      " surface points duplicate the position of another point: merge them first");
  }
  if (inconsistent > 0)
  {
    // TetGen does not need oriented facets, so this is not an error.
    m.warning("TetGen: the surface is not consistently oriented (" + std::to_string(inconsistent) +
      " edges are traversed twice in the same direction)");
  }
  const Id unused = static_cast<Id>(std::count(used.begin(), used.end(), 0));
  if (unused > 0)
  {
    m.warning("TetGen: " + std::to_string(unused) +
      " points are used by no triangle; inside points are kept as mesh vertices");
  }
}
} // namespace

TetGenResult tetgenMesh(const SurfaceView& surface, const TetGenOptions& options, const Monitor& m)
{
  if (surface.points.type != ValueType::Float32 && surface.points.type != ValueType::Float64)
  {
    throw Error("TetGen: point coordinates must be float or double");
  }
  if (std::isnan(options.radiusEdgeRatio) || std::isnan(options.maxVolume))
  {
    throw Error("TetGen: the radius-edge ratio and the maximum volume must be numbers");
  }
  if (options.radiusEdgeRatio > 0.0 && options.radiusEdgeRatio < 1.0)
  {
    throw Error("TetGen: radius-edge ratio " + formatNumber(options.radiusEdgeRatio) +
      " is below 1, where TetGen's refinement need not terminate (use >= 1, or <= 0 to disable)");
  }
  m.report(0.0, "TetGen surface check");
  checkSurface(surface, m);
  m.checkAbort();

  // p: mesh a PLC, with facet angle tolerance 179.999999 degrees: TetGen
  // merges adjacent triangles into one facet (and may re-triangulate it) only
  // when they are coplanar up to rounding; its default, 179.9, also merges
  // nearly coplanar ones and so changes the surface (and the enclosed volume);
  // 180 keeps every input edge, which adds acute constrained angles on flat
  // faces and leaves tets above the -a bound. z: zero-based ids, J: keep every
  // input point (no renumbering, so the surface points come first), Q: quiet.
  TetGenResult result;
  result.switches = "p179.999999zJQ";
  if (options.radiusEdgeRatio > 0.0)
  {
    result.switches += "q" + formatNumber(options.radiusEdgeRatio);
  }
  if (options.maxVolume > 0.0 && std::isfinite(options.maxVolume))
  {
    result.switches += "a" + formatNumber(options.maxVolume);
  }
  result.switches += options.extraSwitches;

  tetgenio in;
  fillInput(surface, in);

  if (!terminateInterposed())
  {
    // TetGen's own error path would crash the process: keep the most common
    // error (self-intersection) away with TetGen's intersection check.
    m.warning("TetGen: libtet's terminatetetgen() is in use (errors inside TetGen may crash); "
              "pre-checking the surface for self-intersections");
    m.report(0.05, "TetGen self-intersection check");
    const Id crossing = countIntersectingTriangles(in);
    if (crossing != 0)
    {
      throw Error("TetGen: the surface self-intersects" +
        (crossing > 0 ? ": " + std::to_string(crossing) + " triangles intersect others" : std::string()));
    }
    m.checkAbort();
  }

  m.report(0.1, "TetGen");
  tetgenio out;
  const int code = [&]() {
    ScopedTimer st(m, "TetGen " + result.switches);
    return runTetGen(result.switches, in, out);
  }();
  if (code != 0)
  {
    std::string text = "TetGen: " + tetgenErrorText(code);
    if (code == 3)
    {
      const Id crossing = countIntersectingTriangles(in);
      if (crossing > 0)
      {
        text += ": " + std::to_string(crossing) + " triangles intersect others";
      }
    }
    text += " (switches " + result.switches + ")";
    throw Error(text);
  }
  m.checkAbort();
  m.report(0.9, "TetGen output");

  const Id np = out.numberofpoints;
  const Id ntets = out.numberoftetrahedra;
  const int corners = out.numberofcorners;
  if (ntets <= 0 || out.tetrahedronlist == nullptr || out.pointlist == nullptr || corners < 4)
  {
    throw Error("TetGen produced no tetrahedra (switches " + result.switches + ")");
  }
  const Id nin = surface.points.count;
  if (np < nin)
  {
    throw Error("TetGen returned fewer points (" + std::to_string(np) + ") than the surface has (" +
      std::to_string(nin) + ")");
  }
  TetMesh& mesh = result.mesh;
  mesh.points.assign(out.pointlist, out.pointlist + 3 * np);
  for (Id i = 0; i < nin; ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      if (mesh.points[3 * i + c] != surface.points.coord(i, c))
      {
        throw Error("TetGen renumbered the surface points (point " + std::to_string(i) + " moved)");
      }
    }
  }
  result.inputPoints = nin;

  // TetGen's tets are positive in VTK's sense in practice; check each one
  // with the exact predicate and swap two vertices of the negative ones.
  mesh.tets.resize(static_cast<size_t>(4 * ntets));
  Id flipped = 0, flat = 0;
  const int first = out.firstnumber;
  for (Id t = 0; t < ntets; ++t)
  {
    Id v[4];
    for (int k = 0; k < 4; ++k)
    {
      v[k] = static_cast<Id>(out.tetrahedronlist[t * corners + k]) - first;
      if (v[k] < 0 || v[k] >= np)
      {
        throw Error("TetGen returned a tetrahedron with an out-of-range point id");
      }
    }
    auto P = [&mesh](Id i) { return Vec3{ mesh.points[3 * i], mesh.points[3 * i + 1], mesh.points[3 * i + 2] }; };
    const int o = orientationExact(P(v[0]), P(v[1]), P(v[2]), P(v[3]));
    if (o < 0)
    {
      std::swap(v[2], v[3]);
      ++flipped;
    }
    else if (o == 0)
    {
      ++flat;
    }
    std::copy(v, v + 4, mesh.tets.begin() + 4 * t);
  }
  if (flipped > 0)
  {
    m.message(LogLevel::Debug, "TetGen: " + std::to_string(flipped) + " tetrahedra reoriented");
  }
  if (flat > 0)
  {
    m.warning("TetGen: " + std::to_string(flat) + " tetrahedra have exactly zero volume");
  }
  m.message(LogLevel::Debug,
    "TetGen: " + std::to_string(nin) + " surface points, " + std::to_string(np - nin) + " Steiner points, " +
      std::to_string(ntets) + " tetrahedra");
  m.report(1.0, "TetGen");
  return result;
}

} // namespace tetviz
