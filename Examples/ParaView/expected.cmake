# The combined triangle counts and areas the pvbatch isosurface tests expect
# (6 tets per hex). Measured with the plugin serially
# (scripts/pvbatch.sh Examples/ParaView/isosurfaces.py ...); the -np 2 runs
# must give the same. Blunt Fin: density 0.5 and 2.0; Post: pressure 0.95.
set(TETVIZ_BLUNTFIN_TRIANGLES 21521)
set(TETVIZ_BLUNTFIN_AREA 218.0487368)
set(TETVIZ_POST_TRIANGLES 29804)
set(TETVIZ_POST_AREA 194.6677993)
# Blunt Fin (6 tets/hex) split along density 2.0 (tvTetraSplit; the plain-VTK
# reference, volume_reference.py --split 2.0, gives the same count).
set(TETVIZ_BLUNTFIN_SPLIT_TETS 251624)
# C60 (Data/c60.vti), MaximumError = MaximumWarping = 1 %: the VTK build's
# figures (PYTHONPATH=build/python python3 Examples/Python/simplify.py
# Data/c60.vti 1.0: refine 48201 tetrahedra, decimate 34887); the plugin gives
# the same serially and with -np 2.
set(TETVIZ_C60_REFINE_TETS 48201)
set(TETVIZ_C60_DECIMATE_TETS 34887)
# C60 multiresolution model (Method Refine), levels 4 %, 2 %, 1 % (the last
# is the refinement to 1 % above).
set(TETVIZ_C60_LEVEL4_TETS 28250)
set(TETVIZ_C60_LEVEL2_TETS 38452)
set(TETVIZ_C60_LEVEL1_TETS 48201)
