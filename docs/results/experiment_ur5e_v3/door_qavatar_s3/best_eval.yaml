task: door
robot: ur5e
steps: 78000
eval_episodes: 5
eval_mean_return: 296.1404008
eval_std_return: 153.4694819
eval_success_rate: 0.2
