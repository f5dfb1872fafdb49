task: wipe
robot: ur5e
steps: 82000
eval_episodes: 5
eval_mean_return: 65.35445509
eval_std_return: 21.30204839
eval_success_rate: 0
