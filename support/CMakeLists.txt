# The support layer: utilities that the harness (bench/) and the studies
# (studies/) both use and that know nothing of either -- the worker pool,
# the text buffer, the PNG+SVG plot pages and the Markdown documents with
# their HTML (rendered by cmark-gfm).
# It sits between engines and studies/bench: core -> engines -> support ->
# studies, bench -> cli, with no arrow up.
add_library(walkbench_support pool.c stop.c journal.c textbuf.c plot.c doc.c anim.c)
add_library(walkbench::support ALIAS walkbench_support)
target_include_directories(walkbench_support PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_compile_options(walkbench_support PRIVATE ${WALKBENCH_WARNINGS})
target_link_libraries(walkbench_support PUBLIC walkbench_core PRIVATE PkgConfig::PLPLOT PkgConfig::CJSON PkgConfig::CMARK)
# The program's version, recorded in every journal's plan (journal.c).
target_compile_definitions(walkbench_support PRIVATE WALKBENCH_VERSION="${PROJECT_VERSION}")
