find_package(PkgConfig REQUIRED)
pkg_check_modules(SOCKETCAN REQUIRED IMPORTED_TARGET libsocketcan)
find_package(Threads REQUIRED)

# Transport, protocol, recording and the emulator (model only).
set(hardware_sources
  can_frame.cc can_bus.cc clock.cc allegro_codec.cc in_process_bus.cc socketcan_bus.cc
  can_log.cc allegro_replay.cc allegro_emulator.cc hand_protocol.cc
  allegro_protocol.cc)
set(hardware_headers
  can_frame.h can_bus.h clock.h allegro_codec.h in_process_bus.h socketcan_bus.h can_log.h
  allegro_replay.h allegro_emulator.h hand_protocol.h allegro_protocol.h)
set(hardware_public_deps vsgrasp::model)
# The driver implements the executor's HandInterface.
if(TARGET vsg_executor)
  list(APPEND hardware_sources can_hand_driver.cc allegro_driver.cc rt_loop.cc
    rt_supervisor.cc)
  list(APPEND hardware_headers can_hand_driver.h allegro_driver.h rt_loop.h
    rt_supervisor.h)
  list(APPEND hardware_public_deps vsgrasp::executor)
endif()

vsg_add_module(hardware
  SOURCES ${hardware_sources}
  HEADERS ${hardware_headers}
  PUBLIC_DEPS ${hardware_public_deps}
  PRIVATE_DEPS PkgConfig::SOCKETCAN Threads::Threads)
