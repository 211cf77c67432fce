#include "tetviz/mesh/InputCheck.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace tetviz
{
namespace
{
constexpr Id kNone = std::numeric_limits<Id>::max();

/// The smallest i in [0, n) with bad(i), or kNone. One parallel pass.
template <class Bad>
Id firstBad(Id n, Id grain, Bad&& bad)
{
  if (n <= 0)
  {
    return kNone;
  }
  return tbb::parallel_reduce(
    tbb::blocked_range<Id>(0, n, grain), kNone,
    [&](const tbb::blocked_range<Id>& r, Id acc) {
      if (acc < r.begin())
      {
        return acc;
      }
      // blocks without an early exit (the compiler vectorizes them), then
      // the first bad one of a block that has one
      constexpr Id kBlock = 1024;
      for (Id i = r.begin(); i < r.end(); i += kBlock)
      {
        const Id e = std::min(r.end(), i + kBlock);
        bool any = false;
        for (Id k = i; k < e; ++k)
        {
          any |= bad(k);
        }
        if (any)
        {
          for (Id k = i; k < e; ++k)
          {
            if (bad(k))
            {
              return std::min(acc, k);
            }
          }
        }
      }
      return acc;
    },
    [](Id a, Id b) { return std::min(a, b); });
}

template <class T>
void checkCells(const T* off, Id nc, const T* conn, Id connSize, Id np, const char* what)
{
  if (nc < 0 || connSize < 0)
  {
    throw InputError(std::string("negative ") + what + " count");
  }
  if (nc == 0)
  {
    return;
  }
  if (!off)
  {
    throw InputError(std::string(what) + " array has no offsets");
  }
  if (off[0] != 0)
  {
    std::ostringstream s;
    s << "the " << what << " offsets start at " << off[0] << ", not 0";
    throw InputError(s.str());
  }
  if (static_cast<Id>(off[nc]) != connSize)
  {
    std::ostringstream s;
    s << "the " << what << " offsets end at " << off[nc] << " but the connectivity holds " << connSize << " ids";
    throw InputError(s.str());
  }
  const Id badOffset = firstBad(nc, 4096, [off, connSize](Id c) {
    return (off[c + 1] < off[c]) | (static_cast<Id>(off[c + 1]) > connSize);
  });
  if (badOffset != kNone)
  {
    std::ostringstream s;
    s << what << " " << badOffset << " has offsets " << off[badOffset] << ".." << off[badOffset + 1]
      << " (decreasing or past the " << connSize << " connectivity ids)";
    throw InputError(s.str());
  }
  if (connSize > 0 && !conn)
  {
    throw InputError(std::string(what) + " array has offsets but no connectivity");
  }
  const Id badId = firstBad(connSize, 16384, [conn, np](Id i) {
    return static_cast<std::uint64_t>(static_cast<Id>(conn[i])) >= static_cast<std::uint64_t>(np);
  });
  if (badId != kNone)
  {
    // the cell holding connectivity entry badId
    const T* up = std::upper_bound(off, off + nc + 1, static_cast<T>(badId));
    const Id cell = static_cast<Id>(up - off) - 1;
    std::ostringstream s;
    s << what << " " << cell << " references point " << conn[badId] << " but there are " << np << " points";
    throw InputError(s.str());
  }
}
} // namespace

void checkCellArray(const std::int64_t* offsets, Id numberOfCells, const std::int64_t* connectivity,
  Id connectivitySize, Id numberOfPoints, const char* what)
{
  checkCells(offsets, numberOfCells, connectivity, connectivitySize, numberOfPoints, what);
}

void checkCellArray(const std::int32_t* offsets, Id numberOfCells, const std::int32_t* connectivity,
  Id connectivitySize, Id numberOfPoints, const char* what)
{
  checkCells(offsets, numberOfCells, connectivity, connectivitySize, numberOfPoints, what);
}

void checkTetIds(const TetsView& tets, Id n)
{
  if (tets.count < 0)
  {
    throw InputError("negative tetrahedron count");
  }
  if (tets.count > 0 && !tets.data)
  {
    throw InputError("mesh has tetrahedra but no connectivity array");
  }
  const Id* v = tets.data;
  const Id bad = firstBad(4 * tets.count, 16384,
    [v, n](Id i) { return static_cast<std::uint64_t>(v[i]) >= static_cast<std::uint64_t>(n); });
  if (bad != kNone)
  {
    std::ostringstream s;
    s << "tetrahedron " << bad / 4 << " references point " << v[bad] << " but the mesh has " << n << " points";
    throw InputError(s.str());
  }
}

void checkFinitePoints(const PointsView& points)
{
  if (points.count < 0)
  {
    throw InputError("negative point count");
  }
  if (points.count > 0 && points.data == nullptr)
  {
    throw InputError("mesh has points but no coordinate array");
  }
  if (points.type != ValueType::Float32 && points.type != ValueType::Float64)
  {
    throw InputError("point coordinates must be float32 or float64");
  }
  const Id bad = firstBad(points.count, 8192, [&points](Id i) {
    return !(std::isfinite(points.coord(i, 0)) && std::isfinite(points.coord(i, 1)) && std::isfinite(points.coord(i, 2)));
  });
  if (bad != kNone)
  {
    const auto p = points[bad];
    std::ostringstream s;
    s << "point " << bad << " has a non-finite coordinate (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
    throw InputError(s.str());
  }
}

void checkFiniteScalars(const ScalarView& scalars, const std::string& name)
{
  const Id bad = firstBad(scalars.empty() ? 0 : scalars.count, 8192, [&scalars](Id i) { return !std::isfinite(scalars[i]); });
  if (bad != kNone)
  {
    std::ostringstream s;
    s << "scalar array '" << name << "' is " << (std::isnan(scalars[bad]) ? "NaN" : "infinite") << " at point " << bad;
    throw InputError(s.str());
  }
}

void checkMeshInput(const MeshView& mesh, const InputCheckOptions& options)
{
  checkFinitePoints(mesh.points);
  if (!options.tetIdsChecked)
  {
    checkTetIds(mesh.tets, mesh.points.count);
  }
  if (mesh.hasScalars())
  {
    if (mesh.scalars.count != mesh.points.count)
    {
      std::ostringstream s;
      s << "scalar array '" << options.scalarName << "' has " << mesh.scalars.count << " values for "
        << mesh.points.count << " points";
      throw InputError(s.str());
    }
    if (mesh.scalars.stride < 1 || mesh.scalars.component < 0 || mesh.scalars.component >= mesh.scalars.stride)
    {
      throw InputError("scalar array '" + options.scalarName + "': bad component/stride");
    }
    if (options.finiteScalars)
    {
      checkFiniteScalars(mesh.scalars, options.scalarName);
    }
  }
}

} // namespace tetviz
