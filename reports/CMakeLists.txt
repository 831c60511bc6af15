vsg_add_module(reports
  SOURCES report_data.cc html_report.cc summary.cc
  HEADERS report_data.h html_report.h summary.h paper_reference.h
  PUBLIC_DEPS vsgrasp::analysis vsgrasp::model
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
