task: door
robot: ur5e
steps: 98000
eval_episodes: 5
eval_mean_return: 627.5232778
eval_std_return: 392.5997915
eval_success_rate: 0.6
