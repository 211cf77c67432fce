// tetviz_compare_data A B: loads two VTK XML datasets (any type the generic
// XML reader knows) and checks that they are exactly equal: same dataset
// type, same geometry (image extent/origin/spacing, or point coordinates),
// same cells, and the same point, cell and field arrays (name, type, number
// of components, every value bit for bit). Exit code 0 when equal, 1 when
// different (the first difference is printed), 2 on a read error.

#include <vtkAbstractArray.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLGenericDataObjectReader.h>

#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>

namespace
{

struct Diff
{
  std::string what;
  bool operator()(bool equal, const std::string& message)
  {
    if (!equal && this->what.empty())
    {
      this->what = message;
    }
    return equal;
  }
};

vtkSmartPointer<vtkDataSet> load(const char* path)
{
  vtkNew<vtkXMLGenericDataObjectReader> reader;
  reader->SetFileName(path);
  reader->Update();
  return vtkDataSet::SafeDownCast(reader->GetOutputDataObject(0));
}

bool sameBits(double a, double b)
{
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

bool compareArrays(vtkAbstractArray* a, vtkAbstractArray* b, const std::string& where, Diff& diff)
{
  if (!diff(a->GetDataType() == b->GetDataType(), where + ": different value types"))
    return false;
  if (!diff(a->GetNumberOfComponents() == b->GetNumberOfComponents(), where + ": different component counts"))
    return false;
  if (!diff(a->GetNumberOfTuples() == b->GetNumberOfTuples(), where + ": different tuple counts"))
    return false;
  vtkDataArray* da = vtkDataArray::SafeDownCast(a);
  vtkDataArray* db = vtkDataArray::SafeDownCast(b);
  if (da && db)
  {
    // Every VTK numeric type converts to double exactly except 64-bit integers
    // beyond 2^53, which none of these files hold.
    const int nc = da->GetNumberOfComponents();
    for (vtkIdType t = 0; t < da->GetNumberOfTuples(); ++t)
    {
      for (int c = 0; c < nc; ++c)
      {
        const double va = da->GetComponent(t, c), vb = db->GetComponent(t, c);
        if (!sameBits(va, vb))
        {
          std::ostringstream s;
          s.precision(17);
          s << where << ": tuple " << t << " component " << c << ": " << va << " != " << vb;
          return diff(false, s.str());
        }
      }
    }
    return true;
  }
  vtkStringArray* sa = vtkStringArray::SafeDownCast(a);
  vtkStringArray* sb = vtkStringArray::SafeDownCast(b);
  if (sa && sb)
  {
    for (vtkIdType i = 0; i < sa->GetNumberOfValues(); ++i)
    {
      if (!diff(sa->GetValue(i) == sb->GetValue(i), where + ": string " + std::to_string(i) + " differs"))
        return false;
    }
    return true;
  }
  return diff(false, where + ": unsupported array class " + a->GetClassName());
}

bool compareFields(vtkFieldData* a, vtkFieldData* b, const std::string& where, Diff& diff)
{
  if (!diff(a->GetNumberOfArrays() == b->GetNumberOfArrays(), where + ": different numbers of arrays"))
    return false;
  for (int i = 0; i < a->GetNumberOfArrays(); ++i)
  {
    vtkAbstractArray* x = a->GetAbstractArray(i);
    const char* name = x->GetName() ? x->GetName() : "";
    vtkAbstractArray* y = b->GetAbstractArray(name);
    if (!diff(y != nullptr, where + ": array '" + name + "' missing"))
      return false;
    if (!compareArrays(x, y, where + " array '" + name + "'", diff))
      return false;
  }
  return true;
}

bool compareCellArrays(vtkCellArray* a, vtkCellArray* b, const std::string& where, Diff& diff)
{
  if (!diff(a->GetNumberOfCells() == b->GetNumberOfCells(), where + ": different cell counts"))
    return false;
  vtkNew<vtkIdList> ia, ib;
  for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
  {
    a->GetCellAtId(c, ia);
    b->GetCellAtId(c, ib);
    bool same = ia->GetNumberOfIds() == ib->GetNumberOfIds();
    for (vtkIdType k = 0; same && k < ia->GetNumberOfIds(); ++k)
    {
      same = ia->GetId(k) == ib->GetId(k);
    }
    if (!diff(same, where + ": cell " + std::to_string(c) + " differs"))
      return false;
  }
  return true;
}

bool compare(vtkDataSet* a, vtkDataSet* b, Diff& diff)
{
  if (!diff(std::strcmp(a->GetClassName(), b->GetClassName()) == 0,
        std::string("dataset types differ: ") + a->GetClassName() + " vs " + b->GetClassName()))
    return false;
  if (!diff(a->GetNumberOfPoints() == b->GetNumberOfPoints(), "different point counts"))
    return false;
  if (!diff(a->GetNumberOfCells() == b->GetNumberOfCells(), "different cell counts"))
    return false;

  if (auto* ia = vtkImageData::SafeDownCast(a))
  {
    auto* ib = vtkImageData::SafeDownCast(b);
    int ea[6], eb[6];
    ia->GetExtent(ea);
    ib->GetExtent(eb);
    if (!diff(std::memcmp(ea, eb, sizeof(ea)) == 0, "different extents"))
      return false;
    for (int c = 0; c < 3; ++c)
    {
      if (!diff(sameBits(ia->GetOrigin()[c], ib->GetOrigin()[c]), "different origins") ||
        !diff(sameBits(ia->GetSpacing()[c], ib->GetSpacing()[c]), "different spacings"))
        return false;
    }
  }
  else if (auto* pa = vtkPointSet::SafeDownCast(a))
  {
    auto* pb = vtkPointSet::SafeDownCast(b);
    if (pa->GetPoints() && pb->GetPoints())
    {
      if (!compareArrays(pa->GetPoints()->GetData(), pb->GetPoints()->GetData(), "points", diff))
        return false;
    }
    else if (!diff(!pa->GetPoints() && !pb->GetPoints(), "one dataset has no points"))
      return false;
  }
  else
  {
    return diff(false, std::string("unsupported dataset type ") + a->GetClassName());
  }

  if (auto* pa = vtkPolyData::SafeDownCast(a))
  {
    auto* pb = vtkPolyData::SafeDownCast(b);
    if (!compareCellArrays(pa->GetVerts(), pb->GetVerts(), "verts", diff) ||
      !compareCellArrays(pa->GetLines(), pb->GetLines(), "lines", diff) ||
      !compareCellArrays(pa->GetPolys(), pb->GetPolys(), "polys", diff) ||
      !compareCellArrays(pa->GetStrips(), pb->GetStrips(), "strips", diff))
      return false;
  }
  else if (auto* ua = vtkUnstructuredGrid::SafeDownCast(a))
  {
    auto* ub = vtkUnstructuredGrid::SafeDownCast(b);
    for (vtkIdType c = 0; c < ua->GetNumberOfCells(); ++c)
    {
      if (!diff(ua->GetCellType(c) == ub->GetCellType(c), "cell " + std::to_string(c) + ": different types"))
        return false;
    }
    if (!compareCellArrays(ua->GetCells(), ub->GetCells(), "cells", diff))
      return false;
  }

  return compareFields(a->GetPointData(), b->GetPointData(), "point data", diff) &&
    compareFields(a->GetCellData(), b->GetCellData(), "cell data", diff) &&
    compareFields(a->GetFieldData(), b->GetFieldData(), "field data", diff);
}

} // namespace

int main(int argc, char* argv[])
{
  if (argc != 3)
  {
    std::fprintf(stderr, "usage: tetviz_compare_data A B   (VTK XML files)\n");
    return 2;
  }
  vtkSmartPointer<vtkDataSet> a = load(argv[1]);
  vtkSmartPointer<vtkDataSet> b = load(argv[2]);
  if (!a || !b)
  {
    std::fprintf(stderr, "tetviz_compare_data: cannot read %s\n", !a ? argv[1] : argv[2]);
    return 2;
  }
  Diff diff;
  if (!compare(a, b, diff))
  {
    std::printf("DIFFERENT %s %s: %s\n", argv[1], argv[2], diff.what.c_str());
    return 1;
  }
  std::printf("identical %s %s (%lld points, %lld cells)\n", argv[1], argv[2],
    static_cast<long long>(a->GetNumberOfPoints()), static_cast<long long>(a->GetNumberOfCells()));
  return 0;
}
