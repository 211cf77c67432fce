// tetviz_generate_data: writes the small analytic datasets embedded in Data/,
// deterministically (fixed seeds, values computed in double and rounded once
// to float32, VTK XML with raw appended binary data, little-endian, no
// compression). See Data/README.md for the formulas.
//
//   tetviz_generate_data [--out DIR] [--only c60|scattered|sphere_field]

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLWriter.h>
#include <vtksys/SystemTools.hxx>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace
{

using Vec3 = std::array<double, 3>;

double dist2(const Vec3& a, const Vec3& b)
{
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

// Same writer settings for every file: raw appended binary, no compression,
// explicit byte order and header type (so the bytes do not depend on the
// machine or on VTK's defaults).
void configure(vtkXMLWriter* w)
{
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  w->SetCompressorTypeToNone();
  w->SetByteOrderToLittleEndian();
  w->SetHeaderTypeToUInt64();
  w->SetIdTypeToInt64();
}

bool writeImage(vtkImageData* image, const std::string& path)
{
  vtkNew<vtkXMLImageDataWriter> w;
  configure(w);
  w->SetInputData(image);
  w->SetFileName(path.c_str());
  if (w->Write() != 1)
  {
    std::fprintf(stderr, "tetviz_generate_data: cannot write %s\n", path.c_str());
    return false;
  }
  std::printf("wrote %s\n", path.c_str());
  return true;
}

// Values below this are written as 0 (no float32 denormals in the files).
constexpr double kTiny = 1e-12;

// The 60 vertices of the truncated icosahedron with edge length 2: the even
// (cyclic) permutations of (0, +-1, +-3phi), (+-1, +-(2+phi), +-2phi) and
// (+-phi, +-2, +-(2phi+1)).
std::vector<Vec3> buckyballAtoms()
{
  const double phi = 0.5 * (1.0 + std::sqrt(5.0));
  const Vec3 generators[3] = { { 0.0, 1.0, 3.0 * phi }, { 1.0, 2.0 + phi, 2.0 * phi },
    { phi, 2.0, 2.0 * phi + 1.0 } };
  std::vector<Vec3> atoms;
  for (const Vec3& g : generators)
  {
    for (int signs = 0; signs < 8; ++signs)
    {
      Vec3 s;
      bool duplicate = false;
      for (int c = 0; c < 3; ++c)
      {
        const bool negative = (signs >> c) & 1;
        if (negative && g[c] == 0.0)
        {
          duplicate = true; // -0 is +0
        }
        s[c] = negative ? -g[c] : g[c];
      }
      if (duplicate)
      {
        continue;
      }
      for (int shift = 0; shift < 3; ++shift)
      {
        atoms.push_back({ s[shift % 3], s[(shift + 1) % 3], s[(shift + 2) % 3] });
      }
    }
  }
  return atoms;
}

// c60.vti: 32^3 points, spacing 1, origin 0 (the layout of the thesis's
// BuckyBall). density(x) = sum over the 60 atoms of exp(-|x-a|^2 / (2 sigma^2)),
// atoms on a sphere of radius 11 around the grid centre (15.5,15.5,15.5),
// sigma = 1.2 voxels (edge length 4.44 voxels); values below 1e-12 are 0.
// --c60-size N writes c60-N.vti: the same molecule on an N^3 grid (radius and
// sigma scaled by (N-1)/31, so N = 32 is c60.vti itself), for the larger
// grids of the simplification bench (thesis Table 5.3).
bool writeC60(const std::string& dir, int n = 32)
{
  std::vector<Vec3> atoms = buckyballAtoms();
  if (atoms.size() != 60)
  {
    std::fprintf(stderr, "tetviz_generate_data: %zu buckyball atoms, expected 60\n", atoms.size());
    return false;
  }
  // Check the construction: every atom has exactly 3 neighbours at distance 2.
  for (const Vec3& a : atoms)
  {
    int n = 0;
    for (const Vec3& b : atoms)
    {
      n += std::fabs(dist2(a, b) - 4.0) < 1e-9 ? 1 : 0;
    }
    if (n != 3)
    {
      std::fprintf(stderr, "tetviz_generate_data: buckyball atom with %d neighbours\n", n);
      return false;
    }
  }
  const double f = (n - 1) / 31.0;
  const double centre = 0.5 * (n - 1);
  const double radius = 11.0 * f;
  const double sigma = 1.2 * f;
  const double phi = 0.5 * (1.0 + std::sqrt(5.0));
  const double scale = radius / std::sqrt(9.0 * phi + 10.0); // circumradius of edge-2 solid
  for (Vec3& a : atoms)
  {
    for (int c = 0; c < 3; ++c)
    {
      a[c] = centre + scale * a[c];
    }
  }

  vtkNew<vtkImageData> image;
  image->SetDimensions(n, n, n);
  image->SetOrigin(0.0, 0.0, 0.0);
  image->SetSpacing(1.0, 1.0, 1.0);
  vtkNew<vtkFloatArray> density;
  density->SetName("density");
  density->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  const double k = 1.0 / (2.0 * sigma * sigma);
  vtkIdType id = 0;
  for (int z = 0; z < n; ++z)
  {
    for (int y = 0; y < n; ++y)
    {
      for (int x = 0; x < n; ++x, ++id)
      {
        const Vec3 p = { double(x), double(y), double(z) };
        double v = 0.0;
        for (const Vec3& a : atoms) // fixed order: the sum is reproducible
        {
          v += std::exp(-k * dist2(p, a));
        }
        density->SetValue(id, static_cast<float>(v < kTiny ? 0.0 : v));
      }
    }
  }
  image->GetPointData()->SetScalars(density);
  return writeImage(image, dir + (n == 32 ? std::string("/c60.vti") : "/c60-" + std::to_string(n) + ".vti"));
}

// A uniform double in [0,1) from 53 random bits: unlike
// std::uniform_real_distribution, the same on every standard library.
double uniform01(std::mt19937_64& g)
{
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

// The analytic field of scattered.vtp (see Data/README.md).
double scatteredField(const Vec3& p)
{
  struct Bump
  {
    Vec3 c;
    double sigma, amplitude;
  };
  static const Bump bumps[3] = { { { 0.30, 0.30, 0.30 }, 0.18, 1.0 }, { { 0.70, 0.60, 0.40 }, 0.22, 0.8 },
    { { 0.50, 0.70, 0.75 }, 0.15, 0.6 } };
  double f = 0.0;
  for (const Bump& b : bumps)
  {
    f += b.amplitude * std::exp(-dist2(p, b.c) / (2.0 * b.sigma * b.sigma));
  }
  return f;
}

// scattered.vtp: 2000 points in the unit cube (its 8 corners first, so the
// convex hull is the cube, then 1992 points from mt19937_64 seeded 1996),
// one vertex cell per point, point scalar f evaluated at the stored (float32)
// coordinates.
bool writeScattered(const std::string& dir)
{
  const int total = 2000;
  std::mt19937_64 rng(1996);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(total);
  vtkNew<vtkFloatArray> f;
  f->SetName("f");
  f->SetNumberOfTuples(total);
  vtkNew<vtkCellArray> verts;
  for (vtkIdType i = 0; i < total; ++i)
  {
    float xyz[3];
    if (i < 8)
    {
      for (int c = 0; c < 3; ++c)
      {
        xyz[c] = static_cast<float>((i >> c) & 1);
      }
    }
    else
    {
      for (int c = 0; c < 3; ++c)
      {
        xyz[c] = static_cast<float>(uniform01(rng));
      }
    }
    points->SetPoint(i, xyz);
    const double v = scatteredField({ double(xyz[0]), double(xyz[1]), double(xyz[2]) });
    f->SetValue(i, static_cast<float>(v < kTiny ? 0.0 : v));
    verts->InsertNextCell(1, &i);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);
  poly->GetPointData()->SetScalars(f);

  vtkNew<vtkXMLPolyDataWriter> w;
  configure(w);
  w->SetInputData(poly);
  const std::string path = dir + "/scattered.vtp";
  w->SetFileName(path.c_str());
  if (w->Write() != 1)
  {
    std::fprintf(stderr, "tetviz_generate_data: cannot write %s\n", path.c_str());
    return false;
  }
  std::printf("wrote %s\n", path.c_str());
  return true;
}

// sphere_field.vti: 16^3 points over [-1,1]^3 (spacing 2/15), scalar
// "distance" = |x| (distance to the centre): the isosurface at r is a sphere
// of area 4 pi r^2, enclosing volume 4/3 pi r^3.
bool writeSphereField(const std::string& dir)
{
  const int n = 16;
  const double h = 2.0 / (n - 1);
  vtkNew<vtkImageData> image;
  image->SetDimensions(n, n, n);
  image->SetOrigin(-1.0, -1.0, -1.0);
  image->SetSpacing(h, h, h);
  vtkNew<vtkFloatArray> d;
  d->SetName("distance");
  d->SetNumberOfTuples(static_cast<vtkIdType>(n) * n * n);
  vtkIdType id = 0;
  for (int z = 0; z < n; ++z)
  {
    for (int y = 0; y < n; ++y)
    {
      for (int x = 0; x < n; ++x, ++id)
      {
        const double px = -1.0 + h * x, py = -1.0 + h * y, pz = -1.0 + h * z;
        d->SetValue(id, static_cast<float>(std::sqrt(px * px + py * py + pz * pz)));
      }
    }
  }
  image->GetPointData()->SetScalars(d);
  return writeImage(image, dir + "/sphere_field.vti");
}

void usage()
{
  std::printf("usage: tetviz_generate_data [--out DIR] [--only c60|scattered|sphere_field] [--c60-size N]\n"
              "Writes c60.vti, scattered.vtp and sphere_field.vti (deterministic) into DIR (default .);\n"
              "--c60-size N writes only c60-N.vti, the C60 field on an N^3 grid (N >= 8).\n");
}

} // namespace

int main(int argc, char* argv[])
{
  std::string out = ".";
  std::string only;
  int c60Size = 0;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--c60-size" && i + 1 < argc)
    {
      c60Size = std::atoi(argv[++i]);
      if (c60Size < 8 || c60Size > 1024)
      {
        std::fprintf(stderr, "tetviz_generate_data: --c60-size must be in [8, 1024]\n");
        return 2;
      }
      continue;
    }
    if (a == "--out" && i + 1 < argc)
    {
      out = argv[++i];
    }
    else if (a == "--only" && i + 1 < argc)
    {
      only = argv[++i];
    }
    else if (a == "-h" || a == "--help")
    {
      usage();
      return 0;
    }
    else
    {
      std::fprintf(stderr, "tetviz_generate_data: unknown argument '%s'\n", a.c_str());
      usage();
      return 2;
    }
  }
  if (!only.empty() && only != "c60" && only != "scattered" && only != "sphere_field")
  {
    std::fprintf(stderr, "tetviz_generate_data: unknown dataset '%s'\n", only.c_str());
    return 2;
  }
  if (!vtksys::SystemTools::MakeDirectory(out))
  {
    std::fprintf(stderr, "tetviz_generate_data: cannot create folder %s\n", out.c_str());
    return 1;
  }
  if (c60Size > 0)
  {
    return writeC60(out, c60Size) ? 0 : 1;
  }
  bool ok = true;
  if (only.empty() || only == "c60")
  {
    ok = writeC60(out) && ok;
  }
  if (only.empty() || only == "scattered")
  {
    ok = writeScattered(out) && ok;
  }
  if (only.empty() || only == "sphere_field")
  {
    ok = writeSphereField(out) && ok;
  }
  return ok ? 0 : 1;
}
