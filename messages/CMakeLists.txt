# The messages exchanged between the plant (physics/), the state estimator (estimator/),
# the controller (control/) and the bench: the sensors' samples, the estimator's inputs and
# estimate, the controller's Observation, Reference, Command and TrimPoint. Plain structs,
# headers only; depends on Eigen only, so every room above can name them without linking
# the modules that publish them.
add_library(deltabench_messages INTERFACE)
add_library(deltabench::messages ALIAS deltabench_messages)
target_include_directories(deltabench_messages INTERFACE $<BUILD_INTERFACE:${DELTABENCH_ROOT}>)
target_link_libraries(deltabench_messages INTERFACE Eigen3::Eigen)
