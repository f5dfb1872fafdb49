task: wipe
robot: ur5e
steps: 94000
eval_episodes: 5
eval_mean_return: 109.1045859
eval_std_return: 21.9209663
eval_success_rate: 0
