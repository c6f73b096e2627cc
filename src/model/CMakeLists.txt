# model: pure physics (model.md §3-§4), no state, units in names.
fwuav_layer(model SOURCES air_to_ground.cc antenna.cc channel.cc channel_draws.cc
            channel_kernel.cc channel_model_kernel.cc energy.cc LINK fwuav_util)
# Random123's Philox (Debian's librandom123-dev, header-only) for channel.los = sampled.
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h)
if(NOT RANDOM123_INCLUDE_DIR)
  message(FATAL_ERROR "Random123/philox.h not found: install librandom123-dev "
                      "(scripts/install-deps.sh) or set RANDOM123_INCLUDE_DIR")
endif()
target_include_directories(fwuav_model SYSTEM PRIVATE ${RANDOM123_INCLUDE_DIR})
# The channel kernel's vector math has a fixed operation sequence (simd_math.h): no fused
# multiply-add may be formed from it, so that every build type gives the same bits. (The whole
# project builds with -ffp-contract=off; the kernel's correctness depends on it, so it says so.)
set(channel_kernel_options -ffp-contract=off)
if(FWUAV_SANITIZE)
  # ASan's use-after-scope poisoning of the always-inlined 8-register packs' locals took GCC 12
  # 810 s for the kernel (then one file) at -O1 (104 s without it; 73 s in Release): the sanitizer build keeps
  # ASan's other checks here (heap, global and stack-buffer overflows) and skips that one.
  list(APPEND channel_kernel_options -fno-sanitize-address-use-after-scope)
  # UBSan's pointer checks (alignment, object size, pointer overflow, array bounds) are skipped
  # here too: the kernels reach memory only by memcpy of whole vectors (simd::Load/Store), which
  # ASan checks, and index their lane arrays by compile-time counts. They took 57 s of the
  # §11 kernel's 92 s ASan compile (GCC 12) and a quarter of the oracle tests' time. The
  # arithmetic checks (signed overflow, shifts, conversions) stay.
  list(APPEND channel_kernel_options -fno-sanitize=alignment,object-size,pointer-overflow,bounds)
endif()
set_source_files_properties(channel_kernel.cc channel_model_kernel.cc PROPERTIES COMPILE_OPTIONS
                                                                  "${channel_kernel_options}")

fwuav_test(model_antenna_test antenna_test.cc LIBS fwuav_model)
fwuav_test(model_energy_test energy_test.cc LIBS fwuav_model)
fwuav_test(model_channel_test channel_test.cc LIBS fwuav_model)
fwuav_test(model_channel_kernel_test channel_kernel_test.cc LIBS fwuav_model)
set_source_files_properties(channel_kernel_test.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
fwuav_test(model_channel_models_test channel_models_test.cc LIBS fwuav_model)
set_source_files_properties(channel_models_test.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
fwuav_test(model_air_to_ground_test air_to_ground_test.cc LIBS fwuav_model)
fwuav_test(model_channel_draws_test channel_draws_test.cc LIBS fwuav_model)
fwuav_test(model_channel_draws_simd_test channel_draws_simd_test.cc LIBS fwuav_model)
if(TARGET model_channel_draws_simd_test)  # (it calls Random123's scalar Philox as the reference)
  target_include_directories(model_channel_draws_simd_test SYSTEM PRIVATE ${RANDOM123_INCLUDE_DIR})
endif()
