-- A walking evaluation for scripts/bench_optimize.lua (-D eval=nms.optimisation.eval_walker):
-- one 10 s NMS-ref run scored by the seed's cost, at gains within +-5 % of
-- the default NMS-ref set, so every evaluation walks and costs the same work.
local seed = nms.reflex.resolve((nms.muscles.gains(nms.walker.DEFAULT_GAINS)))
local names = { "k_phi", "G_HAMHFL", "G_GAS", "G_TA", "G_VAS", "G_SOLTA", "G_SOL", "G_HFL", "G_HAM", "G_GLU" }
local params = {}
for _, n in ipairs(names) do
  params[#params + 1] = { name = n, lo = 0.95 * seed[n], hi = 1.05 * seed[n], x0 = seed[n] }
end
local terms = nms.walker.cost_terms("tuned")
return {
  params = params,
  cost = function(x)
    local g = {}
    for k, v in pairs(seed) do g[k] = v end
    for k, v in pairs(x) do g[k] = v end
    return (nms.walker.evaluate(g, { terms = terms }))
  end,
}
