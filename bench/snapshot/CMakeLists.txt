# PNG frames and videos of an episode (`snapshot`, `run --snapshot-at`, `batch
# --snapshot-at`); renders through bench/render when it is built, else says what is missing.
deltabench_module(snapshot
  SOURCES
    snapshots.cc
  PUBLIC_DEPS deltabench::montecarlo)
if(TARGET deltabench_render)
  target_link_libraries(deltabench_snapshot PRIVATE deltabench::render)
  target_compile_definitions(deltabench_snapshot PRIVATE DELTABENCH_HAVE_RENDER=1)
endif()
