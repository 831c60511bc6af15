vsg_add_test(hardware_can_frame_test SOURCES can_frame_test.cc LIBS vsgrasp::hardware)
vsg_add_test(hardware_allegro_codec_test SOURCES allegro_codec_test.cc LIBS vsgrasp::hardware)
vsg_add_test(hardware_in_process_bus_test SOURCES in_process_bus_test.cc LIBS vsgrasp::hardware)
vsg_add_test(hardware_can_log_test SOURCES can_log_test.cc LIBS vsgrasp::hardware)
vsg_add_test(hardware_allegro_replay_test SOURCES allegro_replay_test.cc LIBS vsgrasp::hardware)
if(TARGET vsg_executor)
  set(rig_libs vsgrasp::hardware vsgrasp::datasets)
  vsg_add_test(hardware_allegro_driver_test SOURCES allegro_driver_test.cc LIBS ${rig_libs})
  vsg_add_test(hardware_momentum_observer_test SOURCES momentum_observer_test.cc LIBS ${rig_libs})
  vsg_add_test(hardware_allegro_emulator_test SOURCES allegro_emulator_test.cc LIBS ${rig_libs})
  vsg_add_test(hardware_allegro_protocol_test SOURCES allegro_protocol_test.cc LIBS ${rig_libs})
  vsg_add_test(hardware_reconnect_test SOURCES reconnect_test.cc LIBS ${rig_libs})
  vsg_add_test(hardware_enum_names_test SOURCES enum_names_test.cc LIBS vsgrasp::hardware)
  # The HandInterface conformance suite: SimHand, the driver against the emulator, the driver
  # against the Simbody-backed emulator (cli/sim_emulator.cc, composed here as in cli), the
  # scripted double.
  if(TARGET vsg_sim)
    vsg_add_test(hardware_hand_conformance_test SOURCES hand_conformance_test.cc
      "${PROJECT_SOURCE_DIR}/cli/sim_emulator.cc"
      LIBS ${rig_libs} vsgrasp::sim vsgrasp::planner)
  endif()
  # The two processes of the real-kernel test (run inside qemu only).
  add_executable(hardware_vcan_driver vcan_driver_main.cc)
  target_link_libraries(hardware_vcan_driver PRIVATE ${rig_libs} vsg_warnings)
  add_executable(hardware_vcan_emulator vcan_emulator_main.cc)
  target_link_libraries(hardware_vcan_emulator PRIVATE ${rig_libs} vsg_warnings)
endif()
# Raw-socket tests: on a host without CAN they skip, saying why; inside qemu (below) they run
# against the kernel's CAN stack on vcan0 and must pass.
vsg_add_test(hardware_socketcan_test SOURCES socketcan_test.cc LIBS vsgrasp::hardware)

# Real kernel CAN: boot a Debian kernel under qemu and run the raw-socket tests (and, when
# they exist, the driver against the emulator as two processes) on vcan0. Skips (77) only
# when qemu or the kernel package cannot be had.
if(TARGET hardware_socketcan_test)
  set(qemu_args
    --cache "${CMAKE_BINARY_DIR}/qemu-can"
    --test "$<TARGET_FILE:hardware_socketcan_test>")
  if(TARGET hardware_vcan_driver AND TARGET hardware_vcan_emulator)
    list(APPEND qemu_args
      --two-process "$<TARGET_FILE:hardware_vcan_driver>" "$<TARGET_FILE:hardware_vcan_emulator>")
  endif()
  # The `vsgrasp` command itself: execute --dry-run against emulate --scripted, then canlog.
  # The plan: the built-in Allegro plan's committed file.
  if(TARGET vsgrasp)
    list(APPEND qemu_args --timeout 560 --cli "$<TARGET_FILE:vsgrasp>"
      "${PROJECT_SOURCE_DIR}/datasets/plans/allegro-v4/glue-stick/2-finger-top.json")
  endif()
  add_test(NAME hardware_vcan_qemu
    COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/qemu-can-test.sh" ${qemu_args})
  set_tests_properties(hardware_vcan_qemu PROPERTIES
    LABELS qemu SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
endif()
