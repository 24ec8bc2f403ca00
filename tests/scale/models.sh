# Sourced by the scale tests: the job folder's models, four small test models (each a
# .gltf with its files beside it) and one deliberately corrupt one, models/broken.gltf.
#   scale_models SOURCE_DIR   (into ./models)
scale_models() {
  mkdir -p models
  for m in BoxTextured Box MultiUVTest TextureSettingsTest; do
    cp "$1/tests/assets/gltf/$m/"* models/
  done
  printf '{"asset": {"version": "2.0"}, "meshes": [{"primitives": [{"attributes": {"POSITION": 7}}]}]}' \
    > models/broken.gltf
}
