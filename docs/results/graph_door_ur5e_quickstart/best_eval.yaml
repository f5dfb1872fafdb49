task: door
robot: ur5e
steps: 6000
eval_episodes: 5
eval_mean_return: 52.33310821
eval_std_return: 18.11394174
eval_success_rate: 0
