"""systems.safety"""
