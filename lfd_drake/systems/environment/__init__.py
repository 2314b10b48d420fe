"""systems.environment"""
