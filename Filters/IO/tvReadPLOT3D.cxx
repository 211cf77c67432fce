// tvDatasetReader's PLOT3D reader: grid (xyz) + solution (q) through
// vtkMultiBlockPLOT3DReader (AutoDetectFormatOn), block 0 as a
// vtkStructuredGrid.
#include "tvDatasetReaderInternal.h"

#include "vtkMultiBlockDataSet.h"
#include "vtkMultiBlockPLOT3DReader.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStructuredGrid.h"

#include <cctype>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

using tvDatasetReaderDetail::extensionOf;
using tvDatasetReaderDetail::fileSize;
using tvDatasetReaderDetail::isRegularFile;
using tvDatasetReaderDetail::ReadFailure;

namespace
{
/// One binary PLOT3D layout (the options of vtkMultiBlockPLOT3DReader).
struct Layout
{
  bool byteCount, bigEndian, multiGrid, twoD, doublePrecision, iblank;
};

/// The first bytes of a file (at most `max`).
std::string head(const std::string& file, std::size_t max)
{
  std::ifstream in(file, std::ios::binary);
  std::string b(max, '\0');
  in.read(&b[0], static_cast<std::streamsize>(max));
  b.resize(static_cast<std::size_t>(in.gcount()));
  return b;
}

/// Bytes a grid (xyz) file of this layout holds for the header in b, or -1
/// when the header does not fit the layout (bad record markers, dimensions
/// < 1, header past b). points: the point count of each grid.
double layoutSize(const std::string& b, const Layout& l, std::vector<double>& points)
{
  const std::size_t rec = l.byteCount ? 4 : 0;
  auto get = [&](std::size_t at, long long& v) {
    if (at + 4 > b.size())
      return false;
    std::uint32_t u = 0;
    for (int k = 0; k < 4; ++k)
    {
      const std::uint32_t c = static_cast<unsigned char>(b[at + k]);
      u |= l.bigEndian ? c << (8 * (3 - k)) : c << (8 * k);
    }
    v = static_cast<std::int32_t>(u);
    return true;
  };
  std::size_t at = 0;
  long long grids = 1, marker = 0;
  double size = 0;
  if (l.multiGrid)
  {
    if ((rec && (!get(0, marker) || marker != 4)) || !get(rec, grids) || grids < 1 || grids > 1 << 20)
      return -1;
    at = 2 * rec + 4;
    size += double(at);
  }
  const int nd = l.twoD ? 2 : 3;
  if (rec && (!get(at, marker) || marker != grids * nd * 4))
    return -1;
  at += rec;
  size += double(2 * rec) + double(grids) * nd * 4;
  points.clear();
  for (long long g = 0; g < grids; ++g)
  {
    double n = 1;
    for (int d = 0; d < nd; ++d)
    {
      long long v = 0;
      if (!get(at, v) || v < 1)
        return -1;
      at += 4;
      n *= double(v);
    }
    points.push_back(n);
    size += double(2 * rec) + n * nd * (l.doublePrecision ? 8 : 4) + (l.iblank ? n * 4 : 0);
  }
  return size;
}

/// The binary layout whose size is exactly the grid file's, in the order
/// vtkMultiBlockPLOT3DReader's auto-detection prefers; throws ReadFailure
/// when there is none (a truncated or damaged file: VTK would trust the
/// dimensions it finds and allocate for them, issue 16).
Layout detectLayout(const std::string& file, std::vector<double>& points)
{
  const double have = double(fileSize(file));
  const std::string b = head(file, 1 << 24);
  if (!b.empty() && (std::isdigit(static_cast<unsigned char>(b[0])) || std::isspace(static_cast<unsigned char>(b[0]))))
  {
    throw ReadFailure(file + " looks like an ASCII PLOT3D file, which TetViz does not read (binary only)");
  }
  for (int bc = 1; bc >= 0; --bc)
    for (int be = 1; be >= 0; --be)
      for (int mg = 0; mg <= 1; ++mg)
        for (int ib = 0; ib <= 1; ++ib)
          for (int dp = 0; dp <= 1; ++dp)
            for (int td = 0; td <= 1; ++td)
            {
              const Layout l{ bc == 1, be == 1, mg == 1, td == 1, dp == 1, ib == 1 };
              if (layoutSize(b, l, points) == have)
                return l;
            }
  throw ReadFailure(file + " is truncated or corrupt: its size (" + std::to_string(fileSize(file)) +
    " bytes) fits no binary PLOT3D grid layout (byte order, record markers, grids, 2D/3D, precision, IBlank) for "
    "the dimensions in its header");
}
} // namespace

//------------------------------------------------------------------------------
vtkSmartPointer<vtkDataSet> tvDatasetReader::Internals::ReadPLOT3D(tvDatasetReader* self)
{
  const std::string file = self->FileName;
  if (extensionOf(self->FileName) == ".q")
  {
    throw ReadFailure(file +
      " is a PLOT3D solution (q) file: set FileName to the grid (xyz) file and QFileName to this one");
  }
  std::string q = self->QFileName ? self->QFileName : "";
  if (!q.empty())
  {
    if (!isRegularFile(q))
    {
      throw ReadFailure("PLOT3D solution file not found: " + q);
    }
  }
  else
  {
    q = DefaultQFileName(file);
    if (q.empty() || !isRegularFile(q))
    {
      vtkWarningWithObjectMacro(self, << "no PLOT3D solution file " << (q.empty() ? "(no 'xyz' in the name)" : q)
                                      << " for " << file << ": reading the grid only");
      q.clear();
    }
  }

  // The layout is detected here, from the exact file size, and given to VTK:
  // its own auto-detection trusts whatever dimensions it reads (issue 16).
  std::vector<double> points;
  const Layout l = detectLayout(file, points);
  double total = 0;
  for (double n : points)
    total += n;
  // points (3 coordinates), IBlank, and with a q file 5 solution values and
  // the derived function, in float or double
  const double perPoint = (l.doublePrecision ? 8.0 : 4.0) * (3 + (q.empty() ? 0 : 9)) + (l.iblank ? 4 : 0);
  tvDatasetReaderDetail::checkMemory(file, total * perPoint, "the grid points its header declares");
  if (!q.empty())
  {
    // dims again, the 4 properties and 5 values per point (4 in 2D)
    const std::size_t rec = l.byteCount ? 4 : 0;
    const double grids = double(points.size());
    double need = (l.multiGrid ? 2.0 * rec + 4 : 0) + 2.0 * rec + grids * (l.twoD ? 2 : 3) * 4;
    for (double n : points)
      need += 4.0 * rec + 4 * (l.doublePrecision ? 8 : 4) + n * (l.twoD ? 4 : 5) * (l.doublePrecision ? 8 : 4);
    // VTK allocates for the q file's own dimensions: they must be the grid's
    std::vector<double> qpoints;
    if (layoutSize(head(q, 1 << 24), l, qpoints) < 0 || qpoints != points)
    {
      throw ReadFailure("the PLOT3D solution file " + q + " is corrupt: its header does not give the grid's dimensions");
    }
    if (double(fileSize(q)) < need)
    {
      throw ReadFailure("the PLOT3D solution file " + q + " is truncated: the grid's " +
        std::to_string(static_cast<long long>(total)) + " points need " +
        std::to_string(static_cast<long long>(need)) + " bytes, it has " + std::to_string(fileSize(q)));
    }
  }

  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(file.c_str());
  if (!q.empty())
  {
    reader->SetQFileName(q.c_str());
  }
  reader->AutoDetectFormatOff();
  reader->BinaryFileOn();
  reader->SetHasByteCount(l.byteCount);
  reader->SetMultiGrid(l.multiGrid);
  reader->SetTwoDimensionalGeometry(l.twoD);
  reader->SetDoublePrecision(l.doublePrecision);
  reader->SetIBlanking(l.iblank);
  reader->SetByteOrder(l.bigEndian ? vtkMultiBlockPLOT3DReader::FILE_BIG_ENDIAN
                                   : vtkMultiBlockPLOT3DReader::FILE_LITTLE_ENDIAN);
  reader->SetScalarFunctionNumber(self->ScalarFunctionNumber);
  vtkNew<MessageCatcher> catcher;
  catcher->Watch(reader);
  reader->Update();
  catcher->ThrowIfErrors("the PLOT3D reader failed on " + file + (q.empty() ? "" : " + " + q) + ":");
  ForwardWarnings(self, *catcher);

  vtkMultiBlockDataSet* mb = reader->GetOutput();
  if (!mb || mb->GetNumberOfBlocks() == 0)
  {
    throw ReadFailure("the PLOT3D file " + file + " holds no grid");
  }
  if (mb->GetNumberOfBlocks() > 1)
  {
    vtkWarningWithObjectMacro(
      self, << file << " holds " << mb->GetNumberOfBlocks() << " grids: only the first is read");
  }
  auto* grid = vtkStructuredGrid::SafeDownCast(mb->GetBlock(0));
  if (!grid || grid->GetNumberOfPoints() == 0)
  {
    throw ReadFailure("the PLOT3D file " + file + " gave an empty first grid");
  }
  if (!q.empty() && self->ScalarFunctionNumber >= 0 && !grid->GetPointData()->GetScalars())
  {
    throw ReadFailure("the PLOT3D reader computed no scalars for function number " +
      std::to_string(self->ScalarFunctionNumber) + " on " + q);
  }
  vtkSmartPointer<vtkStructuredGrid> out = vtkSmartPointer<vtkStructuredGrid>::New();
  out->ShallowCopy(grid);
  return out;
}
