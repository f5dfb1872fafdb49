task: door
robot: ur5e
steps: 78000
eval_episodes: 5
eval_mean_return: 338.4598643
eval_std_return: 269.4196687
eval_success_rate: 0.2
