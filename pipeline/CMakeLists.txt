# snowride-pipeline (docs/pipeline.md): the test day stage by stage. It
# stands above every stage and links none of them: each unit of work is a
# separate process running a stage program (ingest, reconstruct, spectral,
# sim, validate), so the library needs only core.
snowride_stage(pipeline)
