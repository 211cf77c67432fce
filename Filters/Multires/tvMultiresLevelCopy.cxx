// The copy of an extracted level into its output (tvMultiresLevelCopyInternal.h).
#include "tvMultiresLevelCopyInternal.h"

#include <vtkAbstractArray.h>
#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDataSetAttributes.h>
#include <vtkIdTypeArray.h>
#include <vtkSMPTools.h>

#include <algorithm>
#include <cstring>

namespace tvMultiresLevel
{
namespace
{
/// Runs f(begin, end) over [0, n): serially below kParallelTuples.
template <class F>
void forTuples(vtkIdType n, F&& f)
{
  if (n < kParallelTuples)
  {
    f(vtkIdType(0), n);
  }
  else
  {
    vtkSMPTools::For(0, n, kParallelTuples / 16, f);
  }
}

template <std::size_t Bytes>
struct Tuple
{
  unsigned char b[Bytes];
};

template <std::size_t Bytes>
void gatherFixed(const void* src, void* dst, const Id* ids, vtkIdType n)
{
  const auto* in = static_cast<const Tuple<Bytes>*>(src);
  auto* out = static_cast<Tuple<Bytes>*>(dst);
  forTuples(n, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType t = b; t < e; ++t)
    {
      out[t] = in[ids[t]];
    }
  });
}

void gatherBytes(const void* src, void* dst, std::size_t bytes, const Id* ids, vtkIdType n)
{
  switch (bytes)
  {
    case 1: return gatherFixed<1>(src, dst, ids, n);
    case 2: return gatherFixed<2>(src, dst, ids, n);
    case 4: return gatherFixed<4>(src, dst, ids, n);
    case 8: return gatherFixed<8>(src, dst, ids, n);
    case 12: return gatherFixed<12>(src, dst, ids, n);
    case 16: return gatherFixed<16>(src, dst, ids, n);
    case 24: return gatherFixed<24>(src, dst, ids, n);
    case 32: return gatherFixed<32>(src, dst, ids, n);
    default: break;
  }
  const auto* in = static_cast<const unsigned char*>(src);
  auto* out = static_cast<unsigned char*>(dst);
  forTuples(n, [&](vtkIdType b, vtkIdType e) {
    for (vtkIdType t = b; t < e; ++t)
    {
      std::memcpy(out + t * bytes, in + ids[t] * bytes, bytes);
    }
  });
}
} // namespace

void gatherTuples(vtkAbstractArray* src, vtkAbstractArray* dst, const Id* ids, vtkIdType n)
{
  auto* s = vtkDataArray::SafeDownCast(src);
  auto* d = vtkDataArray::SafeDownCast(dst);
  if (n > 0 && s && d && s->HasStandardMemoryLayout() && d->HasStandardMemoryLayout() &&
    s->GetDataType() == d->GetDataType() && s->GetNumberOfComponents() == d->GetNumberOfComponents())
  {
    const std::size_t bytes =
      static_cast<std::size_t>(s->GetDataTypeSize()) * static_cast<std::size_t>(s->GetNumberOfComponents());
    gatherBytes(s->GetVoidPointer(0), d->GetVoidPointer(0), bytes, ids, n);
  }
  else
  {
    for (vtkIdType t = 0; t < n; ++t)
    {
      dst->SetTuple(t, ids[t], src);
    }
  }
  dst->Modified();
}

vtkAbstractArray* OutputArrays::array(const std::string& slot, vtkAbstractArray* like, vtkIdType n, bool* kept)
{
  vtkSmartPointer<vtkAbstractArray>& a = this->Pool[slot];
  const bool reuse = a && a->GetReferenceCount() == 1 && std::strcmp(a->GetClassName(), like->GetClassName()) == 0 &&
    a->GetDataType() == like->GetDataType() && a->GetNumberOfComponents() == like->GetNumberOfComponents();
  if (kept)
  {
    // SetNumberOfTuples reallocates (contents lost) only to grow
    *kept = reuse && n * a->GetNumberOfComponents() <= a->GetSize();
  }
  if (!reuse)
  {
    a.TakeReference(like->NewInstance());
    a->SetNumberOfComponents(like->GetNumberOfComponents());
    ++this->Made;
  }
  else
  {
    ++this->Reused;
  }
  a->SetName(like->GetName());
  a->CopyComponentNames(like);
  a->SetNumberOfTuples(n);
  return a;
}

vtkSmartPointer<vtkCellArray> OutputArrays::tets(vtkIdType n, Id*& connectivity)
{
  vtkNew<vtkCellArray::ArrayType64> like;
  auto* conn = static_cast<vtkCellArray::ArrayType64*>(this->array("cells.connectivity", like, 4 * n));
  bool kept = false;
  auto* offsets = static_cast<vtkCellArray::ArrayType64*>(this->array("cells.offsets", like, n + 1, &kept));
  // the values 4 i a reused offsets array holds already (its memory kept)
  const vtkIdType from = kept ? std::min(this->OffsetsFilled, n + 1) : 0;
  tvKernelBridge::VtkInt64* off = offsets->GetPointer(0);
  forTuples(n + 1 - from, [off, from](vtkIdType b, vtkIdType e) {
    for (vtkIdType i = from + b; i < from + e; ++i)
    {
      off[i] = 4 * i;
    }
  });
  this->OffsetsFilled = kept ? std::max(this->OffsetsFilled, n + 1) : n + 1;
  offsets->Modified();
  conn->Modified();
  connectivity = tvKernelBridge::asKernelIds(conn->GetPointer(0));
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->SetData(offsets, conn);
  return cells;
}

void OutputArrays::gatherAttributes(
  vtkDataSetAttributes* in, vtkDataSetAttributes* out, const Id* ids, vtkIdType n, const std::string& prefix)
{
  out->Initialize();
  for (int i = 0; i < in->GetNumberOfArrays(); ++i)
  {
    vtkAbstractArray* a = in->GetAbstractArray(i);
    if (!a)
    {
      continue;
    }
    vtkAbstractArray* copy = this->array(prefix + std::to_string(i), a, n);
    gatherTuples(a, copy, ids, n);
    const int idx = out->AddArray(copy);
    const int attr = in->IsArrayAnAttribute(i);
    if (attr >= 0)
    {
      out->SetActiveAttribute(idx, attr);
    }
  }
}

vtkAbstractArray* OutputArrays::idArray(const char* name, const Id* values, vtkIdType n)
{
  vtkNew<vtkIdTypeArray> like;
  like->SetName(name);
  auto* a = static_cast<vtkIdTypeArray*>(this->array(name, like, n));
  static_assert(sizeof(vtkIdType) == sizeof(Id), "64-bit ids");
  if (n > 0)
  {
    std::memcpy(a->GetPointer(0), values, static_cast<std::size_t>(n) * sizeof(Id));
  }
  a->Modified();
  return a;
}

void OutputArrays::clear()
{
  this->Pool.clear();
  this->OffsetsFilled = 0;
}

} // namespace tvMultiresLevel
