# KubeRay: a Ray cluster for `spg eval --backend ray` (kubectl apply -f docs/ray/raycluster.yaml).
# Needs the KubeRay operator (helm install kuberay-operator kuberay/kuberay-operator).
# The image must hold the same spg as the machine that runs `spg eval` (see docs/scale.md):
#   FROM rayproject/ray:2.61.0-py311
#   COPY . /spg
#   RUN pip install '/spg[ray]'
# Then, from a pod or machine that reaches the head service:
#   spg eval --library lib.json --backend ray --ray-address spg-ray-head-svc:6379 --workers 8
apiVersion: ray.io/v1
kind: RayCluster
metadata:
  name: spg-ray
spec:
  rayVersion: "2.61.0"
  headGroupSpec:
    rayStartParams:
      num-cpus: "0"          # the head schedules, workers evaluate
      dashboard-host: "127.0.0.1"
    template:
      spec:
        containers:
          - name: ray-head
            image: registry.example.org/spg-ray:latest
            env:
              - name: RAY_AUTH_TOKEN          # the same token on every node and on the driver
                valueFrom:
                  secretKeyRef: {name: spg-ray-token, key: token}
            ports:
              - {containerPort: 6379, name: gcs}
            resources:
              limits: {cpu: "1", memory: 4Gi}
              requests: {cpu: "1", memory: 4Gi}
  workerGroupSpecs:
    - groupName: evaluators
      replicas: 4
      minReplicas: 1
      maxReplicas: 16
      rayStartParams:
        num-cpus: "2"
      template:
        spec:
          containers:
            - name: ray-worker
              image: registry.example.org/spg-ray:latest
              env:
                - name: RAY_AUTH_TOKEN
                  valueFrom:
                    secretKeyRef: {name: spg-ray-token, key: token}
              resources:
                limits: {cpu: "2", memory: 6Gi}   # PyBullet and torch per evaluation worker
                requests: {cpu: "2", memory: 6Gi}
