"""systems.controllers"""
