# model: pure physics (SPEC §3-§4), no state, units in names.
fwuav_layer(model SOURCES antenna.cc channel.cc channel_kernel.cc energy.cc LINK fwuav_util)
# Vector math for the channel kernel only; see the comment at the top of channel_kernel.cc.
set_source_files_properties(channel_kernel.cc PROPERTIES COMPILE_OPTIONS "-ffast-math;-fopenmp-simd")

fwuav_test(model_antenna_test antenna_test.cc LIBS fwuav_model)
fwuav_test(model_energy_test energy_test.cc LIBS fwuav_model)
fwuav_test(model_channel_test channel_test.cc LIBS fwuav_model)
