## src/cli: build fragment (owned by the module): the ldpmp program (one
## file per command: mesh, facet, run, verify), its plot scripts, examples
## and command-line tests.
ldpmp_SOURCES += src/cli/main.c src/cli/commands.h src/cli/plot.c \
	src/cli/plot.h src/cli/cmd_mesh.c src/cli/input_geometry.c \
	src/cli/input_geometry.h src/cli/cmd_run.c src/cli/input_run.c \
	src/cli/input_indirect.c src/cli/input_indirect.h \
	src/cli/input_run.h src/cli/run_output.c src/cli/run_output.h \
	src/cli/run_scheme.c src/cli/run_scheme.h \
	src/cli/input_environment.c src/cli/input_environment.h \
	src/cli/input_petsc.c src/cli/input_petsc.h \
	src/cli/run_parallel.c src/cli/run_parallel.h \
	src/cli/resources.c src/cli/resources.h \
	src/cli/input_enum.h src/cli/input_mesostructure.c \
	src/cli/input_mesostructure.h src/cli/cmd_facet.c src/cli/input_material.c \
	src/cli/input_material.h src/cli/input_regions.c src/cli/input_regions.h \
	src/cli/cmd_verify.c
dist_pkgdata_SCRIPTS += scripts/plot_psd.py scripts/plot_run.py \
	scripts/render_cracks.py scripts/plot_facet.py scripts/ldpmp_plotlib.py scripts/ldpmp_paraview.py
TESTS += tests/test_cli.sh tests/test_input_docs.sh tests/test_vtk_mesh.py \
	tests/test_run.sh tests/test_run_output.sh tests/test_facet_examples.sh \
	tests/test_run_indirect.sh tests/test_resources.sh tests/test_input_names.sh \
	tests/test_run_structure.sh tests/test_run_error.sh tests/test_mesh_run.sh \
	tests/test_facet_cli.sh tests/test_environment_cli.sh tests/test_run_materials.sh tests/test_run_threads.sh \
	tests/test_dogbone.sh
EXTRA_DIST += tests/test_cli.sh tests/test_input_docs.sh \
	scripts/gen-input-docs scripts/build tests/test_vtk_mesh.py \
	tests/test_run.sh tests/test_run_output.sh tests/test_facet_examples.sh \
	tests/test_run_indirect.sh tests/test_resources.sh tests/test_input_names.sh \
	tests/test_run_structure.sh tests/test_mesh_run.sh \
	examples/mesh/prism.cfg examples/mesh/prism_run.cfg \
	tests/test_run_error.sh tests/test_facet_cli.sh \
	tests/test_environment_cli.sh tests/test_run_materials.sh tests/test_run_threads.sh examples/facet \
	examples/mesh/box.cfg examples/mesh/cylinder.cfg \
	examples/mesh/notched_beam.cfg examples/tension/tension.cfg \
	examples/compression/compression.cfg examples/biaxial/biaxial.cfg \
	examples/bending/bending.cfg examples/creep/creep.cfg \
	examples/relaxation/relaxation.cfg examples/bimaterial/bimaterial.cfg \
	examples/bimaterial/README.md tests/test_dogbone.sh \
	examples/dogbone/dogbone.cfg examples/dogbone/README.md examples/parallel/prism.cfg
