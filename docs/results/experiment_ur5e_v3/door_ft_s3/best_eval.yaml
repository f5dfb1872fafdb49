task: door
robot: ur5e
steps: 80000
eval_episodes: 5
eval_mean_return: 310.133871
eval_std_return: 62.79547952
eval_success_rate: 0
