// Replacement for TetGen's terminatetetgen(), the function TetGen calls on
// every error (out of memory, self-intersection, input error, ...).
//
// Why: in TetGen 1.5.0 as Debian ships it (libtet1.5), the library version of
// terminatetetgen() frees the mesh (tetgenmesh::freememory) and throws the
// error code; the throw then unwinds through tetrahedralize(), whose local
// tetgenmesh destructor calls freememory() a second time on the dangling
// pools: a double free, i.e. a segmentation fault on *every* TetGen error
// (checked with valgrind). terminatetetgen() is an inline function that the
// library emits as a weak, default-visibility symbol and calls through its
// PLT, so this strong definition in the TetViz kernel (which the dynamic
// linker searches before libtet, a dependency of the kernel) takes its place.
// It only throws; the single freememory() of the destructor releases the mesh.
//
// This file must not include tetgen.h (whose inline definition would clash).
// TetGenMesher.cpp checks at run time that this definition is the one in
// use (tetgenTerminateInterposed) and otherwise pre-checks the surface with
// TetGen's -d switch to keep the most common error (self-intersection) away.

class tetgenmesh;

namespace tetviz
{
namespace detail
{
int tetgenTerminateCalls = 0;
}
} // namespace tetviz

void terminatetetgen(tetgenmesh* /*m*/, int x)
{
  ++tetviz::detail::tetgenTerminateCalls;
  throw x;
}
