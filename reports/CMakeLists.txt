vsg_add_module(reports
  SOURCES report_data.cc html_report.cc summary.cc benchmark_report.cc viewer.cc viewer_scene.cc
  HEADERS report_data.h html_report.h summary.h paper_reference.h benchmark_report.h viewer.h
          viewer_script.h
  PUBLIC_DEPS vsgrasp::analysis vsgrasp::model
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
