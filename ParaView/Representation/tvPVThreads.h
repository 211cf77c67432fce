// TetViz ParaView plugin: the number of threads of each rank (not a VTK
// class; used by the plugin's reader and representation).
//
// The TetViz kernel runs on TBB (the volume mapper's tiles, the sorts, the
// structured split), which by default uses every core of the machine in
// every process: under `mpirun -np N` on one machine each rank would start a
// thread per core, N times more threads than cores. tvPVLimitThreads()
// (called when a TetViz reader or "TetViz Volume" representation is made,
// effective once per process) caps TBB's parallelism at
//   TETVIZ_THREADS, when set (0: no cap), else
//   max(1, cores / ranks on this machine) when there is more than one rank
//   (ranks from OMPI_COMM_WORLD_LOCAL_SIZE, MPI_LOCALNRANKS or
//   PMI_LOCAL_SIZE, else all ranks of the global controller),
// and leaves TBB alone in a serial session.
#ifndef tvPVThreads_h
#define tvPVThreads_h

/// Applies the cap (first call only); returns the threads TBB may use now.
int tvPVLimitThreads();

/// Ranks on this machine (1 in a serial session).
int tvPVLocalRanks();

#endif
