# The server: one replica, its database on a persistent volume, reachable by
# the clients as strider-server:7878. Never run two replicas on one database.
apiVersion: v1
kind: Service
metadata: { name: strider-server }
spec:
  clusterIP: None               # headless: the name resolves to the server pod
  selector: { app: strider-server }
  ports: [ { name: strider, port: 7878 } ]
---
apiVersion: apps/v1
kind: StatefulSet
metadata: { name: strider-server }
spec:
  replicas: 1
  serviceName: strider-server
  selector: { matchLabels: { app: strider-server } }
  template:
    metadata: { labels: { app: strider-server } }
    spec:
      securityContext: { runAsNonRoot: true, runAsUser: 10001, runAsGroup: 10001, fsGroup: 10001 }
      containers:
        - name: server
          image: registry.example.org/strider:1
          args: [ "strider-server", "--db", "/var/lib/strider/strider.db",
                  "--listen", "0.0.0.0:7878", "--token-file", "/etc/strider/token" ]
          ports: [ { name: strider, containerPort: 7878 } ]
          readinessProbe: { tcpSocket: { port: 7878 }, periodSeconds: 5 }
          resources: { requests: { cpu: "1", memory: 1Gi }, limits: { memory: 4Gi } }
          volumeMounts:
            - { name: db, mountPath: /var/lib/strider }
            - { name: token, mountPath: /etc/strider, readOnly: true }
      volumes:
        - name: token
          secret: { secretName: strider-token, defaultMode: 0440 }
  volumeClaimTemplates:
    - metadata: { name: db }
      spec:
        accessModes: [ ReadWriteOnce ]
        resources: { requests: { storage: 10Gi } }
