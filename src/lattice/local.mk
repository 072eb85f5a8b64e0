## src/lattice: build fragment (owned by the module)
