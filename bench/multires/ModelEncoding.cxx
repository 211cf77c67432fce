// A size study of a denser encoding of a refinement model (ModelEncoding.h).
#include "ModelEncoding.h"

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkLZMADataCompressor.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace multiresbench
{
namespace
{
template <class T>
long long lzma(const std::vector<T>& v)
{
  if (v.empty())
    return 0;
  vtkNew<vtkLZMADataCompressor> c;
  const auto* bytes = reinterpret_cast<const unsigned char*>(v.data());
  const std::size_t n = v.size() * sizeof(T);
  std::vector<unsigned char> out(c->GetMaximumCompressionSpace(n));
  return static_cast<long long>(c->Compress(bytes, n, out.data(), out.size()));
}

long long lzmaArray(vtkDataArray* a)
{
  if (!a)
    return 0;
  std::vector<unsigned char> raw(static_cast<std::size_t>(a->GetNumberOfValues()) * a->GetDataTypeSize());
  std::copy_n(static_cast<const unsigned char*>(a->GetVoidPointer(0)), raw.size(), raw.begin());
  return lzma(raw);
}

using Face = std::array<long long, 3>;
Face faceOf(const std::array<long long, 4>& t, int j)
{
  Face f;
  int k = 0;
  for (int m = 0; m < 4; ++m)
    if (m != j)
      f[k++] = t[m];
  std::sort(f.begin(), f.end());
  return f;
}
} // namespace

EncodingStudy studyEncoding(vtkUnstructuredGrid* model)
{
  EncodingStudy r;
  vtkDataArray* created = model->GetCellData()->GetArray("tvCreatedBy");
  vtkDataArray* destroyed = model->GetCellData()->GetArray("tvDestroyedBy");
  vtkDataArray* accuracy = model->GetFieldData()->GetArray("tvStepAccuracy");
  if (!created || !destroyed || !accuracy)
    return r;
  const vtkIdType nt = model->GetNumberOfCells();
  const long long steps = static_cast<long long>(accuracy->GetNumberOfTuples()) - 1;
  std::vector<std::array<long long, 4>> tets(static_cast<std::size_t>(nt));
  std::vector<long long> cb(nt), db(nt);
  std::vector<int32_t> conn32;
  conn32.reserve(4 * static_cast<std::size_t>(nt));
  for (vtkIdType c = 0; c < nt; ++c)
  {
    vtkIdType n;
    const vtkIdType* p;
    model->GetCellPoints(c, n, p);
    if (n != 4)
      return r;
    for (int k = 0; k < 4; ++k)
    {
      tets[c][k] = p[k];
      conn32.push_back(static_cast<int32_t>(p[k]));
    }
    cb[c] = static_cast<long long>(created->GetTuple1(c));
    db[c] = static_cast<long long>(destroyed->GetTuple1(c));
  }
  r.connectivityBytes = lzma(conn32);
  // per step: the tets it creates and removes, in id order
  std::vector<std::vector<vtkIdType>> made(static_cast<std::size_t>(steps)), removed(static_cast<std::size_t>(steps));
  std::vector<int32_t> initial;
  for (vtkIdType c = 0; c < nt; ++c)
  {
    if (cb[c] < -1 || cb[c] >= steps || db[c] < -1 || db[c] >= steps)
      return r;
    if (cb[c] < 0)
      for (int k = 0; k < 4; ++k)
        initial.push_back(static_cast<int32_t>(tets[c][k]));
    else
      made[cb[c]].push_back(c);
    if (db[c] >= 0)
      removed[db[c]].push_back(c);
  }
  std::vector<int32_t> stepVertex, stepCount;
  std::vector<uint8_t> code; // per created tet, in step order: local index (1 or 2 bytes) and face
  std::vector<int32_t> destroyDelta, explicitIds;
  for (vtkIdType c = 0; c < nt; ++c)
    if (cb[c] < 0)
      destroyDelta.push_back(static_cast<int32_t>(db[c] < 0 ? -1 : db[c] + 1));
  std::vector<std::array<long long, 4>> decoded;
  std::vector<std::array<long long, 4>> original;
  for (long long s = 0; s < steps; ++s)
  {
    const auto& m = made[s];
    if (m.empty())
    {
      // a step without tets of its own (e.g. it only records an accuracy)
      stepVertex.push_back(-1);
      stepCount.push_back(0);
      ++r.emptySteps;
      continue;
    }
    // the vertex every created tet holds
    long long p = -1;
    for (long long v : tets[m[0]])
    {
      bool all = true;
      for (vtkIdType c : m)
        all = all && std::find(tets[c].begin(), tets[c].end(), v) != tets[c].end();
      if (all)
      {
        p = v;
        break;
      }
    }
    if (p < 0)
    {
      r.reason = "the tets of step " + std::to_string(s) + " share no vertex";
      return r;
    }
    stepVertex.push_back(static_cast<int32_t>(p));
    stepCount.push_back(static_cast<int32_t>(m.size()));
    std::map<Face, std::pair<int, int>> faces; // face -> (local removed index, face number)
    const auto& rm = removed[s];
    if (rm.size() > 16383)
    {
      r.reason = "step " + std::to_string(s) + " removes more than 16383 tets";
      return r;
    }
    for (std::size_t i = 0; i < rm.size(); ++i)
      for (int j = 0; j < 4; ++j)
        faces[faceOf(tets[rm[i]], j)] = { static_cast<int>(i), j };
    for (vtkIdType c : m)
    {
      const int at = static_cast<int>(std::find(tets[c].begin(), tets[c].end(), p) - tets[c].begin());
      const auto it = faces.find(faceOf(tets[c], at));
      const bool small = rm.size() <= 63; // codes 0..251, 255: an explicit tet
      if (it == faces.end())
      {
        // not the step's vertex on a face of a removed tet: stored explicitly
        ++r.explicitTets;
        if (small)
          code.push_back(255);
        else
        {
          code.push_back(255);
          code.push_back(255);
        }
        for (int k = 0; k < 4; ++k)
          explicitIds.push_back(static_cast<int32_t>(tets[c][k]));
        destroyDelta.push_back(static_cast<int32_t>(db[c] < 0 ? -1 : db[c] - s));
        continue;
      }
      const int i = it->second.first, j = it->second.second;
      if (small)
        code.push_back(static_cast<uint8_t>(4 * i + j));
      else
      {
        code.push_back(static_cast<uint8_t>(((4 * i + j) >> 8) & 0xff));
        code.push_back(static_cast<uint8_t>((4 * i + j) & 0xff));
      }
      destroyDelta.push_back(static_cast<int32_t>(db[c] < 0 ? -1 : db[c] - s));
      // decode: p in the place of the removed tet's vertex j
      std::array<long long, 4> t = tets[rm[i]];
      t[j] = p;
      std::array<long long, 4> a = t, b = tets[c];
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      decoded.push_back(a);
      original.push_back(b);
    }
  }
  r.applicable = true;
  r.decodes = decoded == original;
  r.tetBytes = lzma(initial) + lzma(code) + lzma(explicitIds);
  r.destroyBytes = lzma(destroyDelta);
  r.stepBytes = lzma(stepVertex) + lzma(stepCount);
  r.pointBytes = lzmaArray(model->GetPoints()->GetData());
  for (int i = 0; i < model->GetPointData()->GetNumberOfArrays(); ++i)
    r.scalarBytes += lzmaArray(model->GetPointData()->GetArray(i));
  r.accuracyBytes = lzmaArray(accuracy);
  r.bytes = r.tetBytes + r.destroyBytes + r.stepBytes + r.pointBytes + r.scalarBytes + r.accuracyBytes;
  return r;
}
} // namespace multiresbench
