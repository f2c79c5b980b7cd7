# snowride-ingest: SIE and delimited-text logs -> run stores (docs/ingest.md).
# expat: the SIE XML metadata; Threads: pthread_once for the CRC table.
snowride_stage(ingest LIBS sr::expat sr::libcjson Threads::Threads m)
