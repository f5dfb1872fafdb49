task: door
robot: ur5e
steps: 98000
eval_episodes: 5
eval_mean_return: 970.9019296
eval_std_return: 4.841980819
eval_success_rate: 1
