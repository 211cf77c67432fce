// Generator of the tetrahedron-splitting tables (thesis 4.2.2 "Building the
// table"; layout and conventions in Kernel/include/tetviz/split/TetSplit.h).
//
// For every configuration, the block (the part of the tetrahedron between
// the bounding values) is built on the regular tetrahedron with rational
// vertices (1,1,1), (-1,1,-1), (1,-1,-1), (-1,-1,1) (positive orientation),
// with the class values of the configuration (three-value: 0, v = 1, 2;
// five-value: 0, q1 = 1, 2, q2 = 3, 4), and tetrahedralized by CGAL's
// Delaunay_triangulation_3 on the exact kernel (Epeck): the blocks are full of
// cospherical points and CGAL breaks the ties by its symbolic perturbation,
// which depends only on the points (deterministic). Checks, all exact
// (rational arithmetic), before anything is written:
//  - every tetrahedron of every block has positive volume;
//  - the blocks of a configuration fill the tetrahedron: below + above ==
//    tet (81 cases), bottom + inner + top == tet (two values crossing);
//  - the same two hold for random values of the same configuration (a
//    decomposition valid for one set of values could in principle turn a
//    tetrahedron inside out for another: this rejects it);
//  - every internal facet is shared by exactly two tetrahedra; the orderings
//    are topological orders of the oriented adjacency graph (a cyclic
//    pattern, which no viewpoint can produce in an acyclic decomposition, is
//    counted and reported).
// Then writes the C++ tables (deterministic text) to the given file.
//
//   generate_split_tables OUT.inc        write the tables
//   generate_split_tables --stats        print the counts only
//
// The exact blocks (points, Delaunay tetrahedralization, facets, orderings,
// faces, volume checks) are split_tables_blocks.cpp.
#include "split_tables_blocks.h"

#include "tetviz/contour/MarchingTetrahedra.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace splitgen;

namespace
{
// Deterministic generator (the standard distributions are not portable).
struct Rng
{
  std::uint64_t s;
  std::uint64_t next()
  {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return s;
  }
  // a rational in (lo, hi), lo < hi
  Q between(const Q& lo, const Q& hi)
  {
    const std::uint64_t n = 1 + this->next() % 9999;
    return lo + (hi - lo) * Q(static_cast<long>(n)) / Q(10000);
  }
};

const Q kTetVolume6 = det6(refPoint(0), refPoint(1), refPoint(2), refPoint(3));

struct Tables
{
  std::vector<Block> blocks; // pool, [0] = empty
  // blocks are shared by the rows with the same tets and the same faces (the
  // faces depend on the geometry of the indices, not on the tets alone)
  std::map<std::pair<std::vector<Tet>, std::vector<std::vector<int>>>, int> index;
  int single[81][2];
  Polygon polygons[81];
  int inner[625];
  int innerStrict = 0, innerFace = 0, innerThesis = 0, singleTwo = 0;
  int maxSingleTets = 0, maxInnerTets = 0, maxSingleFacets = 0, maxInnerFacets = 0;
  int cyclicPatterns = 0, totalPatterns = 0, randomChecks = 0, perturbedReference = 0;
  int rejectedTooMany = 0, rejectedInvalid = 0, maxPulled = 0, maxFaces = 0, maxFaceSize = 0;

  int add(const Block& b)
  {
    if (b.tets.empty())
      return 0;
    auto it = this->index.find({ b.tets, b.faces });
    if (it != this->index.end())
      return it->second;
    const int id = static_cast<int>(this->blocks.size());
    this->blocks.push_back(b);
    this->index[{ b.tets, b.faces }] = id;
    this->cyclicPatterns += b.cyclicPatterns;
    this->totalPatterns += 1 << b.facets.size();
    return id;
  }
};

void classesOf(int code, int base, int cl[4])
{
  for (int i = 0; i < 4; ++i)
  {
    cl[i] = code % base;
    code /= base;
  }
}

// Is the inner-block decomposition b valid for the configuration cl: positive
// tets, and (both values crossing) bottom + inner + top == tet, on the class
// values s and on random values of the configuration?
bool validInner(Tables& T, const Block& b, const int cl[4], const Q s[4], Rng& rng, bool strict)
{
  constexpr int kSamples = 200;
  for (int r = 0; r <= kSamples; ++r)
  {
    Q rs[4];
    Q q1(1), q2(3);
    if (r == 0)
    {
      std::copy(s, s + 4, rs);
    }
    else
    {
      q1 = Q(0);
      q2 = rng.between(Q(1, 100), Q(10));
      for (int i = 0; i < 4; ++i)
      {
        switch (cl[i])
        {
          case 0: rs[i] = rng.between(Q(-10), q1); break;
          case 1: rs[i] = q1; break;
          case 2: rs[i] = rng.between(q1, q2); break;
          case 3: rs[i] = q2; break;
          default: rs[i] = rng.between(q2, q2 + Q(10)); break;
        }
      }
    }
    Q vi;
    if (!volume6(b, blockPoints(rs, &q1, 4, &q2, 8), vi))
      return false;
    if (strict)
    {
      Q vb, vt;
      if (!volume6(T.blocks[T.single[case81(rs, q1)][0]], blockPoints(rs, nullptr, 0, &q1, 4), vb) ||
        !volume6(T.blocks[T.single[case81(rs, q2)][1]], blockPoints(rs, &q2, 4, nullptr, 0), vt))
        fail("an outer block is not valid");
      if (vb + vi + vt != kTetVolume6)
        return false;
    }
    ++T.randomChecks;
  }
  return true;
}

void build(Tables& T)
{
  T.blocks.push_back(Block{});
  const Q one(1), three(3);
  Rng rng{ 0x9E3779B97F4A7C15ull };
  Rng pick{ 0x2545F4914F6CDD1Dull };
  constexpr int kSamples = 200;
  // ---- single isosurface: 81 cases, value 1, classes 0, 1, 2
  for (int c = 0; c < 81; ++c)
  {
    int cl[4];
    classesOf(c, 3, cl);
    Q s[4];
    for (int i = 0; i < 4; ++i)
      s[i] = Q(cl[i]);
    T.polygons[c] = polygonOf(c);
    const bool allGrey = cl[0] == 1 && cl[1] == 1 && cl[2] == 1 && cl[3] == 1;
    const PointSet below = blockPoints(s, nullptr, 0, &one, 4);
    const PointSet above = blockPoints(s, &one, 4, nullptr, 0);
    const Block bb = allGrey ? Block{} : makeBlock(below);
    const Block ba = makeBlock(above);
    // exact fill on the reference values
    const Q vb = blockVolume6(bb, below, "case " + std::to_string(c));
    const Q va = blockVolume6(ba, above, "case " + std::to_string(c));
    if (vb + va != kTetVolume6)
      fail("case " + std::to_string(c) + ": the blocks do not fill the tetrahedron");
    // the same decomposition for random values of this case
    for (int r = 0; r < kSamples; ++r)
    {
      Q rs[4];
      for (int i = 0; i < 4; ++i)
        rs[i] = cl[i] == 1 ? Q(0) : (cl[i] == 0 ? rng.between(Q(-10), Q(0)) : rng.between(Q(0), Q(10)));
      const Q zero(0);
      const PointSet rb = blockPoints(rs, nullptr, 0, &zero, 4);
      const PointSet ra = blockPoints(rs, &zero, 4, nullptr, 0);
      const Q sb = blockVolume6(bb, rb, "case " + std::to_string(c) + " (random values)");
      const Q sa = blockVolume6(ba, ra, "case " + std::to_string(c) + " (random values)");
      if (sb + sa != kTetVolume6)
        fail("case " + std::to_string(c) + ": the blocks do not fill the tetrahedron for random values");
      ++T.randomChecks;
    }
    if (bb.tets.size() > 6 || ba.tets.size() > 6)
      fail("case " + std::to_string(c) + ": a block with more than six tetrahedra");
    T.maxPulled = std::max({ T.maxPulled, checkPulling(bb, below, "case " + std::to_string(c)),
      checkPulling(ba, above, "case " + std::to_string(c)) });
    T.single[c][0] = T.add(bb);
    T.single[c][1] = T.add(ba);
    T.singleTwo += (!bb.tets.empty() && !ba.tets.empty()) ? 1 : 0;
    T.maxSingleTets = std::max({ T.maxSingleTets, static_cast<int>(bb.tets.size()), static_cast<int>(ba.tets.size()) });
    T.maxSingleFacets =
      std::max({ T.maxSingleFacets, static_cast<int>(bb.facets.size()), static_cast<int>(ba.facets.size()) });
  }
  // ---- two isosurfaces: 625 configurations, values 1 and 3, classes 0..4
  for (int c = 0; c < 625; ++c)
  {
    T.inner[c] = 0;
    int cl[4];
    classesOf(c, 5, cl);
    Q s[4];
    for (int i = 0; i < 4; ++i)
      s[i] = Q(cl[i]);
    const int c1 = case81(s, one), c2 = case81(s, three);
    const int k1 = tetviz::mt::caseClass(c1), k2 = tetviz::mt::caseClass(c2);
    const bool has0 = std::count(cl, cl + 4, 0) > 0, has4 = std::count(cl, cl + 4, 4) > 0;
    const bool strict = has0 && has4;
    // a value lying on a face of the block (class 5) with the block on the other side of it
    const Polygon p1 = polygonOf(c1), p2 = polygonOf(c2);
    const bool face1 = k1 == 5 && cl[p1.faceVertex] > 1 && (k2 >= 1 && k2 <= 4);
    const bool face2 = k2 == 5 && cl[p2.faceVertex] < 3 && (k1 >= 1 && k1 <= 4);
    if (!strict && !face1 && !face2)
    {
      continue;
    }
    // The decomposition: the Delaunay triangulation of the block for the
    // class values (candidate 0), else for perturbed values of the same
    // configuration (candidates 1, 2, ...): the first one with at most six
    // tetrahedra that stays valid for every sampled set of values.
    Block b;
    int used = -1;
    for (int cand = 0; cand < 64 && used < 0; ++cand)
    {
      Q cs[4];
      for (int i = 0; i < 4; ++i)
      {
        cs[i] = s[i];
        if (cand > 0 && cl[i] != 1 && cl[i] != 3)
        {
          const Q lo = cl[i] == 0 ? Q(-1) : (cl[i] == 2 ? one : three);
          cs[i] = pick.between(lo, lo + Q(2));
        }
      }
      const PointSet ps = blockPoints(cs, &one, 4, &three, 8);
      Block cb = makeBlock(ps);
      if (cb.tets.empty())
        fail("configuration " + std::to_string(c) + ": empty inner block");
      if (cb.tets.size() > 6)
      {
        ++T.rejectedTooMany;
        continue;
      }
      if (!validInner(T, cb, cl, s, rng, strict))
      {
        ++T.rejectedInvalid;
        continue;
      }
      b = cb;
      used = cand;
      T.maxPulled = std::max(T.maxPulled, checkPulling(cb, ps, "configuration " + std::to_string(c)));
    }
    if (used < 0)
      fail("configuration " + std::to_string(c) + ": no valid decomposition with at most six tetrahedra");
    T.perturbedReference += used > 0 ? 1 : 0;
    T.inner[c] = T.add(b);
    T.innerStrict += strict ? 1 : 0;
    T.innerFace += (!strict) ? 1 : 0;
    // the thesis's class-5 rule emits a face facet only when the non-grey vertex is above the value
    T.innerThesis += (strict || (face1 && cl[p1.faceVertex] > 1) || (face2 && cl[p2.faceVertex] > 3)) ? 1 : 0;
    T.maxInnerTets = std::max(T.maxInnerTets, static_cast<int>(b.tets.size()));
    T.maxInnerFacets = std::max(T.maxInnerFacets, static_cast<int>(b.facets.size()));
  }
}

std::string write(const Tables& T)
{
  std::ostringstream o;
  o << "// Generated by Kernel/tools/generate_split_tables.cpp: do not edit.\n"
       "// Tetrahedron-splitting tables (thesis 4.1.1, 4.2, 4.2.2); layout in tetviz/split/TetSplit.h.\n"
       "// Rebuild: cmake --build <build> --target tetviz_update_split_tables\n"
    << "// blocks in the pool (distinct decompositions): " << T.blocks.size() - 1 << "\n"
    << "// 81-case rows with a block on both sides: " << T.singleTwo << "\n"
    << "// 625-case rows with an inner block: " << T.innerStrict + T.innerFace << " (" << T.innerStrict
    << " with both values crossing, " << T.innerFace << " with one value on a face; " << T.innerThesis
    << " by the thesis's class-5 rule)\n"
    << "// max tets per block: " << T.maxSingleTets << " (single), " << T.maxInnerTets
    << " (inner); max internal facets: " << T.maxSingleFacets << ", " << T.maxInnerFacets << "\n"
    << "// depth-order patterns: " << T.totalPatterns << ", of which cyclic (unrealizable): " << T.cyclicPatterns
    << "\n"
    << "// inner blocks triangulated on perturbed values of their configuration: " << T.perturbedReference
    << " (Delaunay candidates rejected: " << T.rejectedTooMany << " with more than six tets, " << T.rejectedInvalid
    << " not valid for every value of the configuration)\n"
    << "// exact checks on random values: " << T.randomChecks << "\n"
    << "// conforming (pulling) decompositions: at most " << T.maxPulled << " tets per block\n";
  // pools
  std::vector<int> tetStart, facetStart, orderStart, faceStart;
  int nt = 0, nf = 0, no = 0, nfc = 0;
  for (const Block& b : T.blocks)
  {
    tetStart.push_back(nt);
    facetStart.push_back(nf);
    orderStart.push_back(no);
    faceStart.push_back(nfc);
    nt += static_cast<int>(b.tets.size());
    nf += static_cast<int>(b.facets.size());
    no += static_cast<int>(b.orders.size());
    for (const auto& f : b.faces)
      nfc += 1 + static_cast<int>(f.size());
  }
  o << "namespace tetviz\n{\nnamespace split\n{\nnamespace generated\n{\n";
  o << "constexpr int kMaxPulledTets = " << T.maxPulled << ";\n";
  o << "constexpr int kStats[8] = { " << T.singleTwo << ", " << T.innerStrict << ", "
    << T.innerStrict + T.innerFace << ", " << T.innerThesis << ", " << T.maxSingleTets << ", " << T.maxInnerTets
    << ", " << T.maxSingleFacets << ", " << T.maxInnerFacets << " };\n";
  o << "constexpr std::uint8_t kTets[" << std::max(nt, 1) << "][4] = {\n";
  for (const Block& b : T.blocks)
    for (const Tet& t : b.tets)
      o << "  { " << t[0] << ", " << t[1] << ", " << t[2] << ", " << t[3] << " },\n";
  o << "};\n";
  o << "constexpr std::uint8_t kFacets[" << std::max(nf, 1) << "][5] = {\n";
  for (const Block& b : T.blocks)
    for (const Facet& f : b.facets)
      o << "  { " << f.v[0] << ", " << f.v[1] << ", " << f.v[2] << ", " << f.from << ", " << f.to << " },\n";
  o << "};\n";
  o << "constexpr std::uint8_t kOrders[" << std::max(no, 1) << "] = {";
  int col = 0;
  for (const Block& b : T.blocks)
    for (int x : b.orders)
      o << (col++ % 24 == 0 ? "\n  " : " ") << x << ",";
  o << "\n};\n";
  o << "// boundary faces of the blocks: size, then the vertices (cyclic, outward)\n";
  o << "constexpr std::uint8_t kFaces[" << std::max(nfc, 1) << "] = {";
  for (const Block& b : T.blocks)
    if (!b.faces.empty())
    {
      o << "\n ";
      for (const auto& f : b.faces)
      {
        o << " " << f.size() << ",";
        for (int x : f)
          o << " " << x << ",";
      }
    }
  o << "\n};\n";
  o << "// block: first tet, first facet, first order entry, first face entry, tets, facets, faces\n";
  o << "constexpr BlockRecord kBlocks[" << T.blocks.size() << "] = {\n";
  for (std::size_t i = 0; i < T.blocks.size(); ++i)
    o << "  { " << tetStart[i] << ", " << facetStart[i] << ", " << orderStart[i] << ", " << faceStart[i] << ", "
      << T.blocks[i].tets.size() << ", " << T.blocks[i].facets.size() << ", " << T.blocks[i].faces.size() << " },\n";
  o << "};\n";
  o << "// 81 cases: block below, block above; polygon size and corners (MT codes)\n";
  o << "constexpr std::uint16_t kSingle[81][2] = {\n";
  for (int c = 0; c < 81; ++c)
    o << "  { " << T.single[c][0] << ", " << T.single[c][1] << " }, // case " << c << "\n";
  o << "};\n";
  o << "constexpr std::int8_t kPolygon[81][6] = {\n";
  for (int c = 0; c < 81; ++c)
  {
    const Polygon& p = T.polygons[c];
    o << "  { " << p.size;
    for (int k = 0; k < 4; ++k)
      o << ", " << p.corners[k];
    o << ", " << p.faceVertex << " },\n";
  }
  o << "};\n";
  o << "constexpr std::uint16_t kInner[625] = {";
  for (int c = 0; c < 625; ++c)
    o << (c % 25 == 0 ? "\n  " : " ") << T.inner[c] << ",";
  o << "\n};\n";
  o << "} // namespace generated\n} // namespace split\n} // namespace tetviz\n";
  return o.str();
}

} // namespace

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: generate_split_tables OUT.inc | --stats\n";
    return 2;
  }
  if (kTetVolume6 <= 0)
  {
    fail("the reference tetrahedron is not positive");
  }
  Tables T;
  build(T);
  const std::string text = write(T);
  if (std::string(argv[1]) == "--stats")
  {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line) && line.rfind("//", 0) == 0)
      std::cout << line << "\n";
    return 0;
  }
  std::ofstream f(argv[1], std::ios::binary);
  f << text;
  if (!f)
  {
    fail(std::string("cannot write ") + argv[1]);
  }
  return 0;
}
