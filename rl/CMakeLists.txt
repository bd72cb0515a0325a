# The reinforcement-learning library beside the client: networks, agents, the training loops
# with gymrpc-train, and sweeps with gymrpc-sweep. It stands on the client's Env interface and
# common/, never on envs/ or server/.
add_subdirectory(tensorboard)

# The networks' matrix products, compiled once per instruction set and picked at run time
# (nn/matrix_kernels.h), with Adam's update: the portable set with the target's flags and, on x86-64, a set with AVX2
# and FMA against Eigen renamed (-DEigen=...), so that its instantiations stay its own.
set(gymrpc_nn_kernels portable)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(APPEND gymrpc_nn_kernels avx2_fma)
endif()
set(gymrpc_nn_kernel_objects)
foreach(kernel IN LISTS gymrpc_nn_kernels)
  add_library(gymrpc_nn_kernel_${kernel} OBJECT nn/adam_kernel.cc nn/matrix_product_kernel.cc)
  target_compile_definitions(gymrpc_nn_kernel_${kernel} PRIVATE GYMRPC_NN_KERNEL_NAMESPACE=${kernel})
  target_include_directories(gymrpc_nn_kernel_${kernel} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(gymrpc_nn_kernel_${kernel} PRIVATE Eigen3::Eigen)
  gymrpc_set_warnings(gymrpc_nn_kernel_${kernel})
  list(APPEND gymrpc_nn_kernel_objects $<TARGET_OBJECTS:gymrpc_nn_kernel_${kernel}>)
endforeach()
if(TARGET gymrpc_nn_kernel_avx2_fma)
  target_compile_definitions(gymrpc_nn_kernel_avx2_fma PRIVATE Eigen=gymrpc_eigen_avx2_fma)
  target_compile_options(gymrpc_nn_kernel_avx2_fma PRIVATE -mavx2 -mfma)
endif()

# Neural networks on Eigen: MLP, losses, Adam.
add_library(gymrpc_nn nn/activation.cc nn/adam.cc nn/loss.cc nn/matrix_kernels.cc nn/mlp.cc
                      nn/mlp_file.cc ${gymrpc_nn_kernel_objects})
target_link_libraries(gymrpc_nn PUBLIC gymrpc_common Eigen3::Eigen)
if(TARGET gymrpc_nn_kernel_avx2_fma)
  target_compile_definitions(gymrpc_nn PRIVATE GYMRPC_NN_HAVE_AVX2_FMA_KERNELS)
endif()
gymrpc_set_warnings(gymrpc_nn)
add_library(gymrpc::nn ALIAS gymrpc_nn)

# The agents: tabular, planning, and (on gymrpc_nn) the deep ones.
add_library(gymrpc_agents
  agents/action_noise.cc
  agents/action_scaling.cc
  agents/actor_critic_agent.cc
  agents/agent_file.cc
  agents/ddpg.cc
  agents/deterministic_policy.cc
  agents/discretizer.cc
  agents/dqn.cc
  agents/exploration.cc
  agents/hyperparameters.cc
  agents/make_agent.cc
  agents/n_step_returns.cc
  agents/network_agent_file.cc
  agents/tuned_hyperparameters.cc
  agents/observation_encoder.cc
  agents/planning.cc
  agents/prioritized_replay.cc
  agents/q_learning.cc
  agents/q_table.cc
  agents/replay_buffer.cc
  agents/sac.cc
  agents/sarsa.cc
  agents/schedule.cc
  agents/sum_tree.cc
  agents/td3.cc
)
target_link_libraries(gymrpc_agents PUBLIC gymrpc_common gymrpc_nn)
gymrpc_set_warnings(gymrpc_agents)
add_library(gymrpc::agents ALIAS gymrpc_agents)

# The training loop and gymrpc-train.
add_library(gymrpc_train
  train/checkpoint.cc
  train/command_line.cc
  train/tool_main.cc
  train/connection_flags.cc
  train/csv_writer.cc
  train/episode_trace.cc
  train/evaluation.cc
  train/frame_stack_observation.cc
  train/kwargs_flag.cc
  train/loop.cc
  train/progress_line.cc
  train/training_bookkeeping.cc
  train/training_settings.cc
  train/training_setup.cc
  train/tuned_loop_settings.cc
  train/vector_loop.cc
)
target_link_libraries(gymrpc_train PUBLIC gymrpc_agents gymrpc_client gymrpc_tensorboard
                                   absl::str_format)
gymrpc_set_warnings(gymrpc_train)
add_library(gymrpc::train ALIAS gymrpc_train)

add_executable(gymrpc-train train/train_main.cc)
target_link_libraries(gymrpc-train PRIVATE gymrpc_train)
gymrpc_set_warnings(gymrpc-train)

# One episode of a saved policy, traced step by step for scripts/plot_episode.py.
add_executable(gymrpc-episode train/episode_main.cc)
target_link_libraries(gymrpc-episode PRIVATE gymrpc_train)
gymrpc_set_warnings(gymrpc-episode)

# Hyperparameter sweeps and gymrpc-sweep, which draws its heatmaps with scripts/plot_sweep.py
# (matplotlib: Debian's interpreter when the build found it).
add_library(gymrpc_sweep
  sweep/baseline.cc
  sweep/combinations.cc
  sweep/csv_fields.cc
  sweep/evaluation_file.cc
  sweep/grid.cc
  sweep/hyperparameter_check.cc
  sweep/runs_csv.cc
  sweep/scheduler.cc
  sweep/summary.cc
  sweep/sweep_directory.cc
  sweep/sweep_flags.cc
  sweep/sweep_plan.cc
  sweep/sweep_progress.cc
  sweep/train_sweep_run.cc
)
target_link_libraries(gymrpc_sweep PUBLIC gymrpc_train)
gymrpc_set_warnings(gymrpc_sweep)

add_executable(gymrpc-sweep sweep/sweep_main.cc)
target_link_libraries(gymrpc-sweep PRIVATE gymrpc_sweep)
if(GYMRPC_SYSTEM_PYTHON)
  set(gymrpc_plot_python ${GYMRPC_SYSTEM_PYTHON})
else()
  set(gymrpc_plot_python python3)
endif()
target_compile_definitions(
  gymrpc-sweep PRIVATE GYMRPC_PLOT_PYTHON="${gymrpc_plot_python}"
                       GYMRPC_PLOT_SWEEP_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_sweep.py")
gymrpc_set_warnings(gymrpc-sweep)
