# Clients as a Deployment: scale replicas up and down at will; a removed pod's
# leases expire and its work goes to the others.
apiVersion: apps/v1
kind: Deployment
metadata: { name: strider-client }
spec:
  replicas: 20
  selector: { matchLabels: { app: strider-client } }
  template:
    metadata: { labels: { app: strider-client } }
    spec:
      # The image's user is not root; fsGroup makes the token (mode 0440) readable.
      securityContext: { runAsNonRoot: true, runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001 }
      containers:
        - name: client
          image: registry.example.org/strider:1   # built from docker/Dockerfile
          # --threads as the CPU limit: in a container a client sees all the node's cores.
          args: [ "strider-client", "--connect", "strider-server:7878",
                  "--token-file", "/etc/strider/token", "--threads", "4" ]
          resources: { requests: { cpu: "4" }, limits: { cpu: "4" } }
          volumeMounts: [ { name: token, mountPath: /etc/strider, readOnly: true } ]
      volumes:
        - name: token
          secret: { secretName: strider-token, defaultMode: 0440 }
