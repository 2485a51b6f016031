# The support layer: utilities that the harness (bench/) and the studies
# (studies/) both use and that know nothing of either -- the worker pool
# and the journaled pool on it, the text buffer, the PNG+SVG plot pages
# and the Markdown documents with their HTML (rendered by cmark-gfm).
# It sits between engines and studies/bench: core -> engines -> support ->
# studies, bench -> cli, with no arrow up.
# The journaled pool (jpool.c) runs its units on the worker pool or across
# MPI ranks: jpool_mpi.c is the one file that includes <mpi.h>, and the
# only reason to link MPI.  A build without MPI (WALKBENCH_WITH_MPI=OFF)
# compiles jpool_nompi.c in its place (never both: they define the same
# functions) and links no MPI; then walkbench says so when an MPI launcher
# starts it.
if(WALKBENCH_WITH_MPI)
  set(wb_jpool_backend jpool_mpi.c)
  set(wb_mpi_libs MPI::MPI_C)
else()
  set(wb_jpool_backend jpool_nompi.c)
  set(wb_mpi_libs "")
endif()
add_library(walkbench_support pool.c stop.c journal.c jpool.c ${wb_jpool_backend} textbuf.c plot.c doc.c anim.c)
target_include_directories(walkbench_support PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(walkbench_support PUBLIC walkbench_core
  PRIVATE walkbench_warnings PkgConfig::PLPLOT PkgConfig::CJSON PkgConfig::CMARK ${wb_mpi_libs})
# The program's version, recorded in every journal's plan (journal.c).
target_compile_definitions(walkbench_support PRIVATE WALKBENCH_VERSION="${PROJECT_VERSION}")
