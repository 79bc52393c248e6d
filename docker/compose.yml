# A server and N clients on one Docker host:
#   echo "$(head -c 32 /dev/urandom | base64)" > docker/token   # shared secret
#   docker compose -f docker/compose.yml up --scale client=4
# then, in another shell:
#   docker compose -f docker/compose.yml exec server \
#     strider run create --db /var/lib/strider/strider.db \
#       --model /opt/strider/share/strider/models/homo.xml \
#       --population 1000 --generations 1000 --seed 1 --name homo
#   docker compose -f docker/compose.yml exec server strider status --db /var/lib/strider/strider.db
services:
  server:
    build: { context: .., dockerfile: docker/Dockerfile }
    image: strider
    command: >
      strider-server --db /var/lib/strider/strider.db
                     --listen 0.0.0.0:7878 --token-file /run/secrets/strider_token
    volumes: [ "strider-db:/var/lib/strider" ]
    secrets: [ strider_token ]
    ports: [ "7878:7878" ]
  client:
    image: strider
    depends_on: [ server ]
    command: >
      strider-client --connect server:7878 --token-file /run/secrets/strider_token
    secrets: [ strider_token ]
    deploy: { replicas: 2 }
volumes:
  strider-db: {}
secrets:
  strider_token: { file: ./token }
