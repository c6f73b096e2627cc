# nn layer: the numerical core of the dueling double-DQN (model.md §7): network, Adam, replay buffer,
# learner, safetensors checkpoints. Float32 on Eigen, with AVX-512 kernels for the 64-wide products.
fwuav_layer(nn
  SOURCES adam.cc dqn_checkpoint.cc dqn_learner.cc dueling_network.cc gemm.cc replay_buffer.cc safetensors.cc
  LINK fwuav_util)
# std::sqrt without errno, so that Adam's loop vectorises (no other math-semantics change).
set_source_files_properties(adam.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# GCC 12 flags the deliberately uninitialised `__Y = __Y` inside its own AVX-512 intrinsics
# (_mm512_setzero_ps, _mm512_set1_ps) as -Wmaybe-uninitialized: a known false positive.
set_source_files_properties(gemm.cc PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")
target_link_libraries(fwuav_nn PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
if(FWUAV_WITH_OPENBLAS)
  target_compile_definitions(fwuav_nn PUBLIC EIGEN_USE_BLAS FWUAV_WITH_OPENBLAS)
  target_link_libraries(fwuav_nn PUBLIC BLAS::BLAS)
endif()

fwuav_test(nn_gemm_test gemm_test.cc LIBS fwuav_nn)
fwuav_test(nn_dueling_network_test dueling_network_test.cc LIBS fwuav_nn)
fwuav_test(nn_adam_test adam_test.cc LIBS fwuav_nn)
fwuav_test(nn_replay_buffer_test replay_buffer_test.cc LIBS fwuav_nn)
fwuav_test(nn_safetensors_test safetensors_test.cc LIBS fwuav_nn)
fwuav_test(nn_dqn_learner_test dqn_learner_test.cc LIBS fwuav_nn SECONDS 42 20)
if(FWUAV_BUILD_TESTS AND FWUAV_SANITIZE)
  # Learning a bandit takes ~60 s under the sanitizers and exercises nothing the other learner
  # tests do not: it runs in the other builds.
  set_property(TEST nn_dqn_learner_test APPEND PROPERTY ENVIRONMENT
               "GTEST_FILTER=-DqnLearner.LearnsATinyBandit")
endif()
fwuav_test(nn_dqn_target_test dqn_target_test.cc LIBS fwuav_nn)
