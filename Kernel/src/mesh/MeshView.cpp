#include "tetviz/mesh/MeshView.h"

#include <sstream>

namespace tetviz
{
const char* valueTypeName(ValueType t)
{
  switch (t)
  {
    case ValueType::Float32: return "float32";
    case ValueType::Float64: return "float64";
    case ValueType::Int8: return "int8";
    case ValueType::UInt8: return "uint8";
    case ValueType::Int16: return "int16";
    case ValueType::UInt16: return "uint16";
    case ValueType::Int32: return "int32";
    case ValueType::UInt32: return "uint32";
    case ValueType::Int64: return "int64";
    case ValueType::UInt64: return "uint64";
  }
  return "unknown";
}

void MeshView::checkIndices() const
{
  if (this->points.count > 0 && this->points.data == nullptr)
  {
    throw Error("mesh has points but no coordinate array");
  }
  if (this->points.type != ValueType::Float32 && this->points.type != ValueType::Float64)
  {
    throw Error("point coordinates must be float32 or float64");
  }
  const Id n = this->points.count;
  for (Id t = 0; t < this->tets.count; ++t)
  {
    const Id* v = this->tets[t];
    for (int k = 0; k < 4; ++k)
    {
      if (v[k] < 0 || v[k] >= n)
      {
        std::ostringstream s;
        s << "tetrahedron " << t << " references point " << v[k] << " but the mesh has " << n << " points";
        throw Error(s.str());
      }
    }
  }
  if (!this->scalars.empty() && this->scalars.count != n)
  {
    std::ostringstream s;
    s << "the scalar field has " << this->scalars.count << " values for " << n << " points";
    throw Error(s.str());
  }
}
} // namespace tetviz
