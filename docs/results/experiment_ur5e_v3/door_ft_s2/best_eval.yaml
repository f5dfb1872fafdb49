task: door
robot: ur5e
steps: 100000
eval_episodes: 5
eval_mean_return: 293.9308641
eval_std_return: 54.45520849
eval_success_rate: 0
