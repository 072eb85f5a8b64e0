## src/geometry: build fragment (owned by the module)
