# Safe-MADDPG for the warehouse (wire train SCENARIO --algo safe-maddpg --config
# configs/safe-maddpg-warehouse.yaml): MADDPG's warehouse config, with only the
# safe distance constrained (the other two cost kinds' limits out of reach;
# docs/train.md, Safe-MADDPG on the warehouse).
lr_actor: 0.001
lr_critic: 0.001
batch: 256              # smaller batches, four times as many updates for the same wall time
update_every: 25
warmup: 4800            # two rounds of 8 environments x 300 decisions
share_parameters: true  # the responders are alike
action_features: true   # critics see what each chosen move leads to
shaping: 10             # potential-based shaping toward the nearest open incident
explore_epsilon: 0.2    # a fifth of the exploring actions drawn uniformly
replay_capacity: 300000 # 1.5 GB on layout A 2x4
checkpoint_every: 100
eval_window: 100
cost_limits: [0, 1e6, 1e6]
