# The effects' sources: registry.c and, for each line of effects.def,
# <name>.c; adding an effect is its file and its line there.
fs = import('fs')
effects_src = files('registry.c')
foreach line : fs.read('effects.def').split('\n')
  if line.startswith('CL_EFFECT(') or line.startswith('CL_SCENE_EFFECT(')
    effects_src += files(line.split('(')[1].split(',')[0].strip() + '.c')
  endif
endforeach
