# The deltabench command, in rooms (each a library target with the dependencies it has;
# no room links a room above it):
#   stats       statistics: summaries, intervals, comparisons, Sobol indices (common only)
#   io          atomic files, CSV, plots, external tools, version
#   scenario    INI files, the key table, scenario assembly, events, manifests, plug-in loading
#   episode     one episode: set-up, events, termination, metrics, telemetry, plug-in adapter
#   montecarlo  the batch engine: randomisation, experiment designs, worker pool, episode
#               table, batch summary, shards, MPI
#   studies     sweeps, reproduce, sensitivity (Sobol indices), failure envelopes,
#               falsification (NLopt)
#   render      headless OpenGL scenes (EGL)           (optional: libepoxy, libpng)
#   snapshot    PNG frames and videos of an episode    (renders when render is built)
#   viewer      the interactive window (GLFW + ImGui)  (optional)
#   cli         the commands and their options; the `deltabench` executable
add_subdirectory(stats)
add_subdirectory(io)
add_subdirectory(scenario)
add_subdirectory(episode)
add_subdirectory(montecarlo)
add_subdirectory(studies)
add_subdirectory(render)
add_subdirectory(snapshot)
add_subdirectory(viewer)
add_subdirectory(cli)
if(DELTABENCH_BUILD_BENCHMARKS)
  add_subdirectory(perf)
endif()
