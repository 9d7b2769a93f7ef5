# Tools that produce bundled data live beside what they make (core/render/tools for the
# assets); the fruit model library is built by scripts/make_models.sh with `sortcell`.
# tools/fuzz.sh runs the fuzz targets of tests/fuzz.
