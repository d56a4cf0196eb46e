"""Reading and writing shapes and morphs (SVG, raster images)."""
