"""What the commands share."""

CONFIG_HELP = "experiment YAML file, or a shipped experiment's name (see `lfd-drake list`)"
