# The executor runs on a hand's real-time computer: it links only `model` (and through it Eigen).
vsg_add_module(executor
  SOURCES hand_interface.cc config.cc virtual_springs.cc contact_detector.cc momentum_observer.cc
          executor.cc
  HEADERS hand_interface.h config.h virtual_springs.h contact_detector.h momentum_observer.h
          executor.h
  PUBLIC_DEPS vsgrasp::model)
