vsg_add_test(fuzz_parsers_test SOURCES parsers_fuzz_test.cc
  LIBS vsgrasp::datasets vsgrasp::model vsgrasp::hardware vsgrasp::analysis LABELS fuzz)
