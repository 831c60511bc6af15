find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

vsg_add_module(analysis
  SOURCES sweep.cc results_store.cc metrics.cc runner.cc
  HEADERS sweep.h results_store.h metrics.h runner.h
  PUBLIC_DEPS vsgrasp::model
  PRIVATE_DEPS SQLite::SQLite3 Threads::Threads)
