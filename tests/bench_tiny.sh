# The smallest bench plan, for the sharding tests (sourced): the quick sweep of one material
# at 16x16 without the layer family, 11 points, a few seconds.
TINY=(--quick --no-family --materials materials/skin.json --sizes 16 --peak-size 16 --no-plots)
