task: wipe
robot: ur5e
steps: 86000
eval_episodes: 5
eval_mean_return: 97.38471821
eval_std_return: 25.56365301
eval_success_rate: 0
