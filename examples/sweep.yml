# An example sweep: PPO and SAC, two seeds each, on the fully actuated UArm II, with a short budget
# (minutes on two cores). Run it with
#     robustarms sweep examples/sweep.yml                 # local process pool
#     robustarms sweep examples/sweep.yml --backend ray   # Ray tasks (pip install 'robustarms[distributed]')
# A second run reuses the finished runs (same configuration) and only re-evaluates them; change the
# budget and it refuses them unless --refresh. The format is in `robustarms sweep --help`.
algos: [ppo, sac]
envs: [robustarms/UArmII-AAA-v1]
seeds: [0, 1]
residual: null
timesteps: 20000
out: runs/sweep-example
leaderboard: runs/sweep-example/leaderboard.csv
eval: {episodes: 5, worst_case: false, robustness: false}
