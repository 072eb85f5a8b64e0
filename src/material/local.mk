## src/material: build fragment (owned by the module)
pkginclude_HEADERS += include/ldpmp/material.h
