task: wipe
robot: ur5e
steps: 76000
eval_episodes: 5
eval_mean_return: 83.81909872
eval_std_return: 31.32830171
eval_success_rate: 0
