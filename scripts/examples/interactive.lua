-- Study "the prompt": nms -i scripts/examples/interactive.lua
-- leaves you at the prompt with a walking NMS-ref in `sim`. Try:
--   help()                 help(sim.push)         sim:run(2)      (Ctrl-C stops it)
--   sim:joint("knee_l")    sim:set_<Tab>          for i = 1, 3 do      (continues on >>)
sim = nms.walker.build({})
nms.walker.record(sim)
print("sim = NMS-ref with " .. nms.muscles.DEFAULT_GAINS .. " gains; help() lists the API")
