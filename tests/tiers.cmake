# Test tiers as ctest labels. Every test has exactly one kind, which says what it needs:
#   unit   the CPU alone (no Vulkan device, no display, no external program)
#   gpu    a Vulkan device (lavapipe in the suite), validation on
#   x11    a private Xvfb as well (one at a time: RESOURCE_LOCK nacre_xvfb)
#   phys   Blender's Cycles (skips with 77 where it is absent)
#   slurm  a single-node Slurm the test starts (root; skips with 77 otherwise)
# and "slow" marks what the everyday tier leaves out: the README's test command runs
# `ctest -LE slow` (within 240 s of ctest on two cores), `tools/build.sh test --full` and CI run
# everything. `ctest -L gpu`, `ctest -L slow` and so on pick one tier (docs/testing.md).
# nacre_add_test gives unit or gpu by its CPU flag; the tests made with add_test, and those whose
# kind differs from that, are labelled here. The configure step fails on a test without a kind.

function(nacre_label kind)
  foreach(t ${ARGN})
    if(TEST ${t})
      set_tests_properties(${t} PROPERTIES LABELS ${kind})
    endif()
  endforeach()
endfunction()

nacre_label(unit install test_cases bench_shard test_ref_gpu_split check_layers test_corpus_sh)
# The shell tests drive the CLI, which renders (Vulkan) or checks (no device) by command.
nacre_label(gpu cli cli_look cli_scene cli_cost cli_anim bench_quick bench_env test_embed test_stability_hostile
  cli_lost_fault cli_lost_tmpfs cli_lost_interrupt cli_lost_caps)
nacre_label(x11 test_view_shot test_view_reload test_view_cli test_view_scene test_embed_window)
nacre_label(phys test_phys test_phys_env test_phys_truth test_phys_ground test_knife_cycles test_angle_cycles test_fit bench_phys cli_unwrap)
nacre_label(slurm bench_slurm)

# The slow tier: each costs a minute or more of a 2-core machine, or starts a service or Blender,
# and is covered in part by faster tests of the same code (named beside each).
set(NACRE_SLOW_TESTS
  bench_quick      # the quick sweep end to end; bench_shard runs the same sweep code on a tiny plan
  bench_slurm      # the sweep through Slurm's daemons; bench_shard runs the shard and merge code
  test_phys        # Cycles renders; test_phys_medium and the refusals in bench_phys stay fast
  test_phys_env    # Cycles with an environment; test_render_envspec holds nacre and the reference
  test_phys_truth  # the ground truth in Cycles; its refusals and test_optics's closed forms stay fast
  test_phys_ground # Cycles' floor and nacre's scene of it; test_render_shadow holds nacre's shadows
  test_knife_cycles # Cycles' knife edge through a medium; test_blur_law holds nacre's widths on GPU and reference
  test_angle_cycles # Cycles' slab at five light angles; test_optics holds the closed forms on the CPU
  test_fit         # fits against Cycles; test_fit_search tests the search on the CPU
  bench_phys       # the bench's error against Cycles
  cli_unwrap       # Blender's unwrap; the engine's own charts face the same checks in test_lightmap_uv
  # The GPU's highest quality against the stored reference where a frame costs the most (32
  # layers at 64 taps on 512-texel light maps); deep32's other modes run every day.
  test_ref_gpu_deep32_lightmap)
foreach(t ${NACRE_SLOW_TESTS})
  if(TEST ${t})
    set_property(TEST ${t} APPEND PROPERTY LABELS slow)
  endif()
endforeach()

nacre_check_labels(${CMAKE_CURRENT_SOURCE_DIR})

# COST: the longest tests first, so -j packs the rest around them (seconds on an idle 2-core
# machine, measured 2026-12-24; ctest refines them from its own runs in CTestCostData.txt).
foreach(pair
    bench_quick:96 test_view_shot:85 bench_slurm:61 test_phys:53 test_lightmap_uv:37 test_lightmap_uv_corpus:27 bench_shard:26 test_gltf_suite:25
    test_ref_gpu_deep32_lightmap:24 test_blur_law:24 test_stability_hostile:23 cli:21 test_stability_extreme:20
    test_render_reload:18 test_render_grazing:17 test_render_samples:16 cli_lost_interrupt:15 test_embed:14
    test_view_scene:13 test_render_paths:12 test_view_reload:12 test_stability_view:11)
  string(REPLACE ":" ";" kv ${pair})
  list(GET kv 0 t)
  list(GET kv 1 cost)
  if(TEST ${t})
    set_tests_properties(${t} PROPERTIES COST ${cost})
  endif()
endforeach()
