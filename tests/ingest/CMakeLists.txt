# ingest tests: SIE writer/reader, decoder language, text logs, manifest,
# QA checks, bad inputs (CLI), fuzz replays.
snowride_unit_test(ingest_sie_write test_sie_write.c LIBS snowride-ingest)
target_include_directories(test_ingest_sie_write PRIVATE ${CMAKE_SOURCE_DIR}/ingest)
snowride_unit_test(ingest_sie_realdata test_sie_realdata.c LIBS snowride-ingest)
snowride_unit_test(ingest_sie_fastpath test_sie_fastpath.c LIBS snowride-ingest)
snowride_unit_test(ingest_sie_decoder test_sie_decoder.c LIBS snowride-ingest)
target_include_directories(test_ingest_sie_decoder PRIVATE ${CMAKE_SOURCE_DIR}/ingest)
snowride_unit_test(ingest_qa test_qa.c LIBS snowride-ingest)
snowride_unit_test(ingest_qa_flatline test_qa_flatline.c LIBS snowride-ingest)
snowride_unit_test(ingest_qa_order test_qa_order.c LIBS snowride-ingest)
snowride_unit_test(ingest_qa_codes test_qa_codes.c LIBS snowride-ingest)
snowride_unit_test(ingest_bad_input test_bad_input.c LIBS snowride-ingest)
add_dependencies(test_ingest_bad_input prog-ingest)
snowride_unit_test(ingest_textlog test_textlog.c LIBS snowride-ingest)
snowride_unit_test(ingest_convert test_convert.c LIBS snowride-ingest)
snowride_unit_test(ingest_time_index test_time_index.c LIBS snowride-ingest)
snowride_unit_test(ingest_convert_outputs test_convert_outputs.c LIBS snowride-ingest)
snowride_unit_test(ingest_convert_stream test_convert_stream.c LIBS snowride-ingest)
add_dependencies(test_ingest_convert_outputs prog-ingest)
add_dependencies(test_ingest_time_index prog-ingest)

# Fuzz targets: the replay runs each over its seed corpus (small files made by
# tests/ingest/corpus/make_corpus.c's writer calls, committed) and over the
# real SIE files when ../shared is present (skipped when absent).
set(SR_REAL_SIE ${CMAKE_SOURCE_DIR}/../shared/realdata/sie)
snowride_fuzz_target(ingest_sie_block fuzz_sie_block.c
  CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/corpus/sie_block;${SR_REAL_SIE}" LIBS snowride-ingest)
snowride_fuzz_target(ingest_sie_xml fuzz_sie_xml.c
  CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/corpus/sie_xml;${SR_REAL_SIE}/decoders" LIBS snowride-ingest)
target_include_directories(fuzz_ingest_sie_xml_replay PRIVATE ${CMAKE_SOURCE_DIR}/ingest)
if(TARGET fuzz_ingest_sie_xml)
  target_include_directories(fuzz_ingest_sie_xml PRIVATE ${CMAKE_SOURCE_DIR}/ingest)
endif()
snowride_fuzz_target(ingest_textlog fuzz_textlog.c
  CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/corpus/textlog" LIBS snowride-ingest)
snowride_cli_test(ingest COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_ingest.sh)
