# Sourced by the benches that sweep every mesh in ../shared/data (generalisation.sh,
# dreamer_sweep.sh). Needs DATA. Sets OBJECTS, unless given, to "ycb:<name> ... ycbv:<id> ... lm:<id>".
# object_mesh O: sets set_ and name (O's parts), mesh=(--mesh FILE [--paint]: geometry-only models are
# painted) and id (the YCB number or BOP obj id, whose parity splits tuning from held-out objects).
if [[ -z ${OBJECTS:-} ]]; then
  OBJECTS=""
  for d in "$DATA"/ycb_textured/*/; do [[ -d $d ]] && OBJECTS+=" ycb:$(basename "$d")"; done
  for set in ycbv lm; do
    for f in "$DATA/${set}_models"/obj_*.ply; do
      [[ -f $f ]] && OBJECTS+=" $set:$((10#$(basename "$f" .ply | cut -c5-)))"
    done
  done
fi
object_mesh() {
  set_=${1%%:*} name=${1#*:}
  case $set_ in
    ycb) mesh=(--mesh "$(ls "$DATA/ycb_textured/$name"/*.obj | head -1)"); id=$((10#${name:0:3})) ;;
    *) mesh=(--mesh "$DATA/${set_}_models/$(printf 'obj_%06d.ply' "$name")" --paint); id=$name ;;
  esac
}
