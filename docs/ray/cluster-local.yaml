# `ray up docs/ray/cluster-local.yaml`: a Ray cluster on machines you already have (SSH access).
# Every machine needs Python 3.11 with the same spg installed: pip install 'spg[ray]'.
# Then on the head: spg eval --library lib.json --backend ray --ray-address auto --workers 16
# (or from another machine of the network: --ray-address HEAD_IP:6379).
cluster_name: spg
provider:
  type: local
  head_ip: 10.0.0.10
  worker_ips: [10.0.0.11, 10.0.0.12]
auth:
  ssh_user: spg
  ssh_private_key: ~/.ssh/id_ed25519
min_workers: 2
max_workers: 2
setup_commands:
  - pip install 'spg[ray] @ git+https://example.org/spg.git'   # the same spg on every node
head_start_ray_commands:
  - ray stop
  - ray start --head --port=6379 --num-cpus=0 --autoscaling-config=~/ray_bootstrap_config.yaml --disable-usage-stats
worker_start_ray_commands:
  - ray stop
  - ray start --address=$RAY_HEAD_IP:6379 --disable-usage-stats
