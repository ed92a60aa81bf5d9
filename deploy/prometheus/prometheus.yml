# Prometheus scraping eelab's GET /metrics (server/metrics.hpp lists the series).
# Check it with: promtool check config deploy/prometheus/prometheus.yml
global:
  scrape_interval: 15s
  evaluation_interval: 15s
scrape_configs:
  - job_name: eelab
    metrics_path: /metrics
    # A server with --tls-cert/--tls-key (beyond loopback) is scraped over HTTPS:
    # scheme: https
    # tls_config:
    #   ca_file: /etc/prometheus/eelab-cert.pem  # the server's certificate, or the lab CA's
    # With --auth-reads the server wants the read token here too (a file Prometheus can read).
    # authorization:
    #   type: Bearer
    #   credentials_file: /etc/prometheus/eelab-token
    static_configs:
      - targets: ["127.0.0.1:8080"]
        labels:
          instance_name: eelab-lab
